// F28335 shim against the host register model (label dsp). The shim sources
// are the device sources; c28x_hw.h redirects their register blocks to
// c28x_model and applies the device's write semantics.
#include <gtest/gtest.h>

#include <cstring>

extern "C" {
#include "c28x/pil_port.h"
#include "c28x_shim.h"
#include "regmodel/c28x_regmodel.h"
}

namespace {

constexpr uint32_t kBit(unsigned n) { return 1UL << n; }

const c28x_mbox_map_t *map_for(uint32_t id)
{
    for (const auto &m : c28x_mbox_map) {
        if (m.id == id) return &m;
    }
    return nullptr;
}

class C28xShim : public ::testing::Test {
protected:
    void SetUp() override
    {
        c28x_model_reset();
        c28x_device_reset();
    }

    // Whole unit brought up as on the device, BCU with its default parameters.
    void unit_up()
    {
        abs_bcu_params_t p;
        abs_bcu_default_params(&p, ABS_ALG_NSMCR);
        ASSERT_TRUE(c28x_bcu_unit_init(&p));
    }

    // the bus side of the eCAN model, as the M4F PIL image drives it (c28x/pil_port.h)
    static void deliver(const abs_can_frame_t &f)
    {
        ASSERT_TRUE(c28x_pil_deliver(&f)) << "no receive mailbox for 0x" << std::hex << f.id;
    }
};

// ------------------------------------------------------------------ timer
TEST_F(C28xShim, TimerPeriodFor1kHzAt150MHzIs149999)
{
    EXPECT_EQ(c28x_timer_period_counts(150000000UL, 1000UL), 149999UL);
    EXPECT_EQ(c28x_timer_period_counts(150000000UL, 500UL), 74999UL);
    EXPECT_EQ(c28x_timer_period_counts(150000000UL, 0UL), 0UL);
    EXPECT_EQ(c28x_timer_period_counts(150500000UL, 1000UL), 0UL); // not whole MHz

    ASSERT_TRUE(hal_time_start(C28X_BCU_PERIOD_US));
    EXPECT_EQ(c28x_model.timer0.PRD, 149999UL);
    EXPECT_EQ(c28x_model.timer0.TIM, 149999UL);      // TRB reloaded the counter
    EXPECT_EQ(c28x_model.timer0.TPR, 0u);
    EXPECT_EQ(c28x_model.timer0.TPRH, 0u);
    EXPECT_NE(c28x_model.timer0.TCR & C28X_TCR_TIE, 0u);
    EXPECT_EQ(c28x_model.timer0.TCR & C28X_TCR_TSS, 0u); // running
    EXPECT_EQ(hal_time_period_us(), 1000UL);
}

TEST_F(C28xShim, MonotonicTimeFromPeriodsAndCounter)
{
    ASSERT_TRUE(hal_time_start(1000UL));
    c28x_dev.periods = 7u;
    c28x_model.timer0.TIM = 149999UL - 150UL * 250UL; // 250 us into the period
    EXPECT_EQ(hal_time_now_us(), 7250UL);
    EXPECT_EQ(hal_time_periods(), 7UL);
}

// ------------------------------------------------------------------ clocks
TEST_F(C28xShim, SystemInitSetsPll150MHzClocksAndPie)
{
    c28x_model.sysctrl.PLLSTS = 0x0001u;
    ASSERT_TRUE(c28x_system_init());
    EXPECT_EQ(c28x_model.sysctrl.PLLCR, 10u);   // 30 MHz x 10 = 300 MHz VCO
    EXPECT_EQ((c28x_model.sysctrl.PLLSTS & C28X_PLLSTS_DIVSEL_MASK) >> C28X_PLLSTS_DIVSEL_SHIFT, 2u); // /2
    EXPECT_EQ(c28x_model.sysctrl.PLLSTS & C28X_PLLSTS_MCLKOFF, 0u);   // detection back on
    EXPECT_NE(c28x_model.sysctrl.PCLKCR0 & C28X_PCLKCR0_ECANAENCLK, 0u);
    EXPECT_NE(c28x_model.sysctrl.PCLKCR3 & C28X_PCLKCR3_CPUTIMER0ENCLK, 0u);
    EXPECT_NE(c28x_model.sysctrl.WDCR & C28X_WDCR_WDDIS, 0u);          // off during init
    EXPECT_EQ(c28x_model.pie.PIECTRL, C28X_PIECTRL_ENPIE);
    EXPECT_EQ(c28x_model.pievect.vector[C28X_PIE_VECT_TINT0], &c28x_isr_unexpected);
    EXPECT_EQ(c28x_model.protected_write_violations, 0u);
    EXPECT_EQ(c28x_model.wd_check_violations, 0u);
}

TEST_F(C28xShim, LimpModeIsReported)
{
    c28x_model.sysctrl.PLLSTS = C28X_PLLSTS_MCLKSTS;
    EXPECT_FALSE(c28x_system_init());
}

TEST_F(C28xShim, UnitInitInstallsTimerInterrupt)
{
    unit_up();
    EXPECT_EQ(c28x_model.pievect.vector[C28X_PIE_VECT_TINT0], &c28x_timer0_isr);
    EXPECT_NE(c28x_model.pie.group[0].IER & C28X_PIEIER1_TINT0, 0u);
    EXPECT_NE(c28x_model.cpu_ier & C28X_CPU_IER_INT1, 0u);
    EXPECT_EQ(c28x_model.intm, 0u);
    EXPECT_TRUE(c28x_dev.bcu_ok);
    EXPECT_EQ(c28x_model.protected_write_violations, 0u);
}

// ------------------------------------------------------------------ eCAN
TEST_F(C28xShim, BitTiming1MbitAt150MHz)
{
    c28x_can_timing_t t;
    ASSERT_TRUE(c28x_can_timing(150000000UL, 1000000UL, 800u, &t));
    EXPECT_EQ(t.can_clk_hz, 75000000UL);      // eCAN clock = SYSCLKOUT / 2
    EXPECT_EQ(t.brp, 5u);
    EXPECT_EQ(t.tq_per_bit, 15u);
    EXPECT_EQ(t.tseg1, 11u);
    EXPECT_EQ(t.tseg2, 3u);
    EXPECT_EQ(t.sjw, 3u);
    EXPECT_EQ(t.sample_point_permille, 800u);
    EXPECT_EQ(t.btc, 0x00040252UL);           // BRPREG 4, SJWREG 2, TSEG1REG 10, TSEG2REG 2
    EXPECT_EQ(t.can_clk_hz / (uint32_t(t.brp) * t.tq_per_bit), 1000000UL);

    ASSERT_TRUE(c28x_can_timing(150000000UL, 500000UL, 800u, &t));
    EXPECT_EQ(t.can_clk_hz / (uint32_t(t.brp) * t.tq_per_bit), 500000UL);
    EXPECT_GE(t.tseg1, t.tseg2);
    EXPECT_FALSE(c28x_can_timing(150000000UL, 0UL, 800u, &t));
    EXPECT_FALSE(c28x_can_timing(150000000UL, 7000000UL, 800u, &t)); // not reachable
}

TEST_F(C28xShim, CanInitConfiguresOneMailboxPerDbcMessage)
{
    ASSERT_TRUE(c28x_system_init());
    ASSERT_EQ(hal_can_init(1000000UL), HAL_CAN_OK);
    const auto &e = c28x_model.ecana;
    EXPECT_EQ(e.CANBTC, 0x00040252UL);
    EXPECT_EQ(e.CANES & C28X_CANES_CCE, 0u);   // back to normal mode
    EXPECT_NE(e.CANMC & C28X_CANMC_SCB, 0u);
    EXPECT_NE(e.CANMC & C28X_CANMC_ABO, 0u);
    EXPECT_EQ(e.CANMC & C28X_CANMC_DBO, 0u);
    EXPECT_EQ(e.CANMC & C28X_CANMC_CCR, 0u);
    EXPECT_EQ(e.CANTIOC, C28X_CANTIOC_TXFUNC);
    EXPECT_EQ(e.CANRIOC, C28X_CANRIOC_RXFUNC);
    // GPIO30/31 muxed to CANRXA/CANTXA
    EXPECT_EQ((c28x_model.gpioctrl.GPAMUX2 >> 28) & 0xFu, 0x5u);

    const uint32_t ids[] = {ABS_ID_BCU_CMD_A, ABS_ID_BCU_CMD_B, ABS_ID_RDU_SENSOR_A, ABS_ID_RDU_SENSOR_B,
                            ABS_ID_EMAC_FB_BASE, ABS_ID_EMAC_FB_BASE + 1u, ABS_ID_EMAC_FB_BASE + 2u,
                            ABS_ID_EMAC_FB_BASE + 3u, ABS_ID_PILOT_DEMAND, ABS_ID_BCU_STATUS};
    uint32_t used = 0u;
    for (uint32_t id : ids) {
        const c28x_mbox_map_t *m = map_for(id);
        ASSERT_NE(m, nullptr) << std::hex << id;
        EXPECT_EQ(used & kBit(m->mbox), 0u) << "mailbox shared";
        used |= kBit(m->mbox);
        EXPECT_EQ(c28x_model.ecana_mbox.mbox[m->mbox].MSGID, id << 18);
        EXPECT_NE(e.CANME & kBit(m->mbox), 0u);
        EXPECT_EQ((e.CANMD & kBit(m->mbox)) != 0u, m->receive);
    }
    EXPECT_EQ(e.CANME, used);
    EXPECT_EQ(c28x_model.protected_write_violations, 0u);
}

TEST_F(C28xShim, SendWritesDataDlcIdAndSetsTransmitRequest)
{
    ASSERT_TRUE(c28x_system_init());
    ASSERT_EQ(hal_can_init(1000000UL), HAL_CAN_OK);
    abs_can_frame_t f{};
    f.id = ABS_ID_BCU_CMD_A;
    f.dlc = 6u;
    const uint_least8_t bytes[6] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66};
    std::memcpy(f.data, bytes, sizeof bytes);
    c28x_model.ecana.CANTRS = kBit(29);       // another mailbox already pending

    ASSERT_EQ(hal_can_send(&f), HAL_CAN_OK);
    const c28x_mbox_map_t *m = map_for(ABS_ID_BCU_CMD_A);
    const auto &mb = c28x_model.ecana_mbox.mbox[m->mbox];
    EXPECT_EQ(mb.MSGID, uint32_t(ABS_ID_BCU_CMD_A) << 18);
    EXPECT_EQ(mb.MSGCTRL & C28X_MSGCTRL_DLC_MASK, 6u);
    EXPECT_EQ(mb.MDL, 0x11223344UL);          // DBO = 0: byte 0 in MDL[31:24]
    EXPECT_EQ(mb.MDH, 0x55660000UL);
    EXPECT_EQ(c28x_model.ecana.CANTRS, kBit(m->mbox) | kBit(29)); // only this bit added
    EXPECT_NE(c28x_model.ecana.CANME & kBit(m->mbox), 0u);        // re-enabled

    // Still queued: refused and counted, nothing overwritten.
    f.data[0] = 0x99;
    EXPECT_EQ(hal_can_send(&f), HAL_CAN_BUSY);
    EXPECT_EQ(mb.MDL, 0x11223344UL);
    c28x_model_ecan_complete_tx();
    EXPECT_EQ(hal_can_send(&f), HAL_CAN_OK);
    EXPECT_EQ(mb.MDL, 0x99223344UL);
    hal_can_stats_t s;
    hal_can_get_stats(&s);
    EXPECT_EQ(s.frames_tx, 2u);
    EXPECT_EQ(s.tx_dropped, 1u);

    f.id = ABS_ID_RDU_SENSOR_A;               // a receive-only identifier
    EXPECT_EQ(hal_can_send(&f), HAL_CAN_ERR_ID);
    f.id = ABS_ID_BCU_CMD_B;
    f.dlc = 9u;
    EXPECT_EQ(hal_can_send(&f), HAL_CAN_ERR_PARAM);
}

TEST_F(C28xShim, ReceiveReadsPendingMailboxAndClearsItsFlagOnly)
{
    ASSERT_TRUE(c28x_system_init());
    ASSERT_EQ(hal_can_init(1000000UL), HAL_CAN_OK);
    abs_can_frame_t in{};
    in.id = ABS_ID_EMAC_FB_BASE + 1u;
    in.dlc = 4u;
    const uint_least8_t bytes[4] = {0xA5, 0x03, 0x10, 0x27};
    std::memcpy(in.data, bytes, sizeof bytes);
    deliver(in);
    const c28x_mbox_map_t *m = map_for(in.id);
    c28x_model.ecana.CANRMP |= kBit(20);      // unrelated pending bit must survive

    abs_can_frame_t out{};
    ASSERT_EQ(hal_can_receive(&out), HAL_CAN_OK);
    EXPECT_EQ(out.id, in.id);
    EXPECT_EQ(out.dlc, 4u);
    for (unsigned k = 0; k < 4u; k++) EXPECT_EQ(out.data[k], in.data[k]) << k;
    for (unsigned k = 4; k < 8u; k++) EXPECT_EQ(out.data[k], 0u) << k;
    EXPECT_EQ(c28x_model.ecana.CANRMP & kBit(m->mbox), 0u);
    EXPECT_NE(c28x_model.ecana.CANRMP & kBit(20), 0u);
    EXPECT_EQ(hal_can_receive(&out), HAL_CAN_EMPTY);  // mailbox 20 is not a receive slot
}

TEST_F(C28xShim, OverwrittenFrameIsCountedAsOverrun)
{
    ASSERT_TRUE(c28x_system_init());
    ASSERT_EQ(hal_can_init(1000000UL), HAL_CAN_OK);
    abs_can_frame_t in{};
    in.id = ABS_ID_PILOT_DEMAND;
    in.dlc = 4u;
    deliver(in);
    deliver(in);
    abs_can_frame_t out{};
    ASSERT_EQ(hal_can_receive(&out), HAL_CAN_OK);
    hal_can_stats_t s;
    hal_can_get_stats(&s);
    EXPECT_EQ(s.rx_overruns, 1u);
    EXPECT_EQ(c28x_model.ecana.CANRML, 0u);
}

TEST_F(C28xShim, PeriodHandsEveryPendingFrameToTheBcu)
{
    unit_up();
    abs_rdu_sensor_t rdu{};
    rdu.wheel_speed_radps[0] = 200.0f;
    rdu.wheel_speed_radps[1] = 200.0f;
    rdu.ground_speed_mps = 70.0f;
    rdu.weight_on_wheels = true;
    abs_can_frame_t f{};
    ASSERT_EQ(abs_encode_rdu_sensor(&rdu, 0u, 1u, &f), ABS_MSG_OK);
    deliver(f);
    abs_emac_fb_t fb{};
    fb.pressure_pa = 1.0e6f;
    for (uint16_t i = 0; i < 2u; i++) {
        ASSERT_EQ(abs_encode_emac_fb(&fb, i, 1u, &f), ABS_MSG_OK);
        deliver(f);
    }
    abs_pilot_demand_t dem{};
    dem.demand_pa = 5.0e6f;
    ASSERT_EQ(abs_encode_pilot_demand(&dem, 1u, &f), ABS_MSG_OK);
    deliver(f);
    ASSERT_EQ(c28x_model.ecana.CANRMP, kBit(0) | kBit(2) | kBit(3) | kBit(6));

    c28x_model.timer0.TCR |= C28X_TCR_TIF;
    c28x_model.pie.PIEACK = C28X_PIEACK_GROUP1;
    c28x_timer0_isr();

    EXPECT_EQ(c28x_model.ecana.CANRMP, 0u);
    EXPECT_EQ(c28x_dev.bcu.cnt.frames_ok, 4u);
    EXPECT_EQ(c28x_dev.periods, 1u);
    EXPECT_EQ(c28x_model.timer0.TCR & C28X_TCR_TIF, 0u);     // acknowledged
    EXPECT_EQ(c28x_model.pie.PIEACK & C28X_PIEACK_GROUP1, 0u);
    // The first period sends at least the status frame through its mailbox.
    ASSERT_GE(c28x_dev.task.tx_n, 1u);
    EXPECT_NE(c28x_model.ecana.CANTRS & kBit(map_for(ABS_ID_BCU_STATUS)->mbox), 0u);
    EXPECT_EQ(c28x_dev.task.tx_refused, 0u);

    // The PIL port's CAN core: every requested frame, in the task's order, then TRS -> TA.
    abs_can_frame_t out[C28X_PIL_TX_CAP];
    const uint16_t n = c28x_pil_collect_tx(out);
    ASSERT_EQ(n, c28x_dev.task.tx_n);
    for (uint16_t i = 0; i < n; i++) {
        EXPECT_EQ(out[i].id, c28x_dev.tx[i].id);
        EXPECT_EQ(out[i].dlc, c28x_dev.tx[i].dlc);
        EXPECT_EQ(std::memcmp(out[i].data, c28x_dev.tx[i].data, out[i].dlc), 0);
    }
    EXPECT_EQ(c28x_model.ecana.CANTRS, 0u);
    EXPECT_NE(c28x_model.ecana.CANTA & kBit(map_for(ABS_ID_BCU_STATUS)->mbox), 0u);
    EXPECT_EQ(c28x_pil_tx_refused(), 0u);
    EXPECT_TRUE(c28x_pil_bcu_ok());
    // a frame no receive mailbox takes (a transmit identifier) is refused
    abs_can_frame_t own{};
    own.id = ABS_ID_BCU_STATUS;
    own.dlc = 8u;
    EXPECT_FALSE(c28x_pil_deliver(&own));
}

TEST_F(C28xShim, BusOffAndErrorPassiveAreCountedAndReportedToTheBcu)
{
    unit_up();
    c28x_model_ecan_set_errors(C28X_CANES_BO | C28X_CANES_EP, 255u, 12u);
    c28x_bcu_period();
    hal_can_stats_t s;
    hal_can_get_stats(&s);
    EXPECT_EQ(s.bus_off_events, 1u);
    EXPECT_EQ(s.error_passive_events, 1u);
    EXPECT_TRUE(s.bus_off);
    EXPECT_EQ(s.tx_error_counter, 255u);
    EXPECT_EQ(s.rx_error_counter, 12u);
    EXPECT_EQ(c28x_dev.bcu.bus_errors_external, 2u);

    // Still bus-off: no new event; sends are refused.
    c28x_bcu_period();
    hal_can_get_stats(&s);
    EXPECT_EQ(s.bus_off_events, 1u);
    EXPECT_EQ(c28x_dev.bcu.bus_errors_external, 2u);
    abs_can_frame_t f{};
    f.id = ABS_ID_BCU_STATUS;
    f.dlc = 8u;
    EXPECT_EQ(hal_can_send(&f), HAL_CAN_ERR_BUS_OFF);

    // Recovered (ABO), then bus-off again: a second event.
    c28x_model_ecan_set_errors(0u, 0u, 0u);
    c28x_bcu_period();
    c28x_model_ecan_set_errors(C28X_CANES_BO, 255u, 0u);
    c28x_bcu_period();
    hal_can_get_stats(&s);
    EXPECT_EQ(s.bus_off_events, 2u);
    EXPECT_EQ(c28x_dev.bcu.bus_errors_external, 3u);
}

// An overrun: Timer 0's next tick came while the task ran (TCR.TIF set again
// at its end). Counted then, handed to the BCU by the next period's task, and
// shown by ABS_STATUS_OVERRUN in the next status frame; a period that ends in
// time counts nothing.
TEST_F(C28xShim, ATaskThatRunsPastItsPeriodIsCountedAndReported)
{
    unit_up();
    for (int k = 0; k < 12; ++k) {
        c28x_bcu_period();
    }
    EXPECT_EQ(c28x_dev.overruns, 0u);
    EXPECT_EQ(c28x_dev.bcu.cnt.overruns, 0u);
    c28x_model.timer0_tick_during_task = true;
    c28x_bcu_period();
    EXPECT_FALSE(c28x_model.timer0_tick_during_task);
    EXPECT_NE(c28x_model.timer0.TCR & C28X_TCR_TIF, 0u) << "the next tick is pending";
    EXPECT_EQ(c28x_dev.overruns, 1u);
    EXPECT_EQ(c28x_dev.bcu.cnt.overruns, 0u) << "reported by the next period's task";
    bool shown = false;
    for (int k = 0; k < 10 && !shown; ++k) {
        c28x_bcu_period();   // its acknowledge clears the flag: no second overrun
        EXPECT_EQ(c28x_dev.overruns, 0u) << k;
        EXPECT_EQ(c28x_dev.bcu.cnt.overruns, 1u) << k;
        for (uint16_t i = 0; i < c28x_dev.task.tx_n; ++i) {
            abs_bcu_status_t st;
            uint16_t ctr;
            if (c28x_dev.tx[i].id == ABS_ID_BCU_STATUS &&
                abs_decode_bcu_status(&c28x_dev.tx[i], &st, &ctr) == ABS_MSG_OK) {
                EXPECT_NE(st.status_word & ABS_STATUS_OVERRUN, 0u);
                shown = true;
            }
        }
    }
    EXPECT_TRUE(shown) << "no status frame within 10 periods";
    EXPECT_EQ(hal_time_take_overruns(), 0u);
}

// ------------------------------------------------------------------ watchdog
TEST_F(C28xShim, WatchdogKeysSplitBetweenBackgroundAndPeriod)
{
    unit_up();
    EXPECT_EQ(c28x_model.sysctrl.WDCR & C28X_WDCR_WDDIS, 0u);   // enabled
    EXPECT_EQ(c28x_model.sysctrl.SCSR & C28X_SCSR_WDENINT, 0u); // resets the chip
    EXPECT_EQ(c28x_model.wd_check_violations, 0u);
    ASSERT_EQ(c28x_model.wdkey_writes, 2u);                      // clear at start
    EXPECT_EQ(c28x_model.wdkey_log[0], 0x55u);
    EXPECT_EQ(c28x_model.wdkey_log[1], 0xAAu);
    const uint32_t r0 = c28x_model.wd_counter_resets;

    // Normal operation: background arms once per period, ISR confirms.
    for (int period = 0; period < 3; period++) {
        for (int loop = 0; loop < 5; loop++) c28x_background_once();
        c28x_model.sysctrl.WDCNTR = 100u;
        c28x_bcu_period();
        EXPECT_EQ(c28x_model.sysctrl.WDCNTR, 0u) << period;
    }
    EXPECT_EQ(c28x_model.wd_counter_resets, r0 + 3u);
    ASSERT_EQ(c28x_model.wdkey_writes, 2u + 6u);
    for (unsigned k = 2; k < 8u; k += 2) {
        EXPECT_EQ(c28x_model.wdkey_log[k], 0x55u) << k;     // background
        EXPECT_EQ(c28x_model.wdkey_log[k + 1], 0xAAu) << k; // period
    }

    // Background stalled: the ISR keeps writing 0xAA, but the counter is not
    // cleared after the last arming, so the device would reset.
    c28x_background_once();
    c28x_bcu_period();
    const uint32_t r1 = c28x_model.wd_counter_resets;
    c28x_model.sysctrl.WDCNTR = 50u;
    c28x_bcu_period();
    c28x_bcu_period();
    EXPECT_EQ(c28x_model.wd_counter_resets, r1);
    EXPECT_EQ(c28x_model.sysctrl.WDCNTR, 50u);

    // ISR stalled: the background arms only once, never clears.
    c28x_background_once();
    const uint16_t w = c28x_model.wdkey_writes;
    for (int loop = 0; loop < 10; loop++) c28x_background_once();
    EXPECT_EQ(c28x_model.wdkey_writes, w);
    EXPECT_EQ(c28x_model.wd_counter_resets, r1);
}

// ------------------------------------------------------------------ fault output
TEST_F(C28xShim, FaultOutputIsGpio34AssertedHigh)
{
    ASSERT_TRUE(c28x_system_init());
    hal_fault_init();
    const uint32_t bit = kBit(34u - 32u);
    EXPECT_NE(c28x_model.gpiodata.GPBDAT & bit, 0u);     // asserted from the start
    EXPECT_NE(c28x_model.gpioctrl.GPBDIR & bit, 0u);
    EXPECT_EQ(c28x_model.gpioctrl.GPBPUD & bit, 0u);     // pull-up kept: reset reads as fault
    EXPECT_TRUE(hal_fault_get(HAL_FAULT_BCU));
    hal_fault_set(HAL_FAULT_BCU, false);
    EXPECT_EQ(c28x_model.gpiodata.GPBDAT & bit, 0u);
    EXPECT_FALSE(hal_fault_get(HAL_FAULT_BCU));
    hal_fault_set(HAL_FAULT_BCU, true);
    EXPECT_NE(c28x_model.gpiodata.GPBDAT & bit, 0u);
}

TEST_F(C28xShim, FaultOutputFollowsBcuSensorTimeout)
{
    unit_up();
    // No sensor frames at all: after the sensor timeout the BCU reports it.
    for (uint32_t k = 0; k < 200u; k++) {
        c28x_background_once();
        c28x_bcu_period();
        c28x_model_ecan_complete_tx();
    }
    EXPECT_NE(c28x_dev.bcu.fault_word & ABS_FAULT_RDU_TIMEOUT, 0u);
    EXPECT_TRUE(hal_fault_get(HAL_FAULT_BCU));
    EXPECT_NE(c28x_model.gpiodata.GPBDAT & kBit(2), 0u);
}

// The shim drives GPIO34 from the one firmware rule (abs_bcu_fault_output, the
// same call the Linux process makes through the BCU task), period by period:
// through power-up (time-outs), healthy braking, a wheel-speed loss (DEGRADED),
// and for a refused parameter set.
TEST_F(C28xShim, FaultOutputIsTheFirmwareRuleEveryPeriod)
{
    unit_up();
    uint16_t ctr = 0u;
    bool seen_on = false, seen_off = false;
    for (uint32_t k = 0; k < 400u; k++) {
        abs_can_frame_t f{};
        const bool rdu_lost = (k >= 250u);
        if (k >= 60u) {
            if (!rdu_lost) {
                abs_rdu_sensor_t rdu{};
                rdu.wheel_speed_radps[0] = rdu.wheel_speed_radps[1] = 60.0f * 0.9f / 0.35f;
                rdu.ground_speed_mps = 60.0f;
                rdu.weight_on_wheels = true;
                ASSERT_EQ(abs_encode_rdu_sensor(&rdu, 0u, ctr, &f), ABS_MSG_OK);
                deliver(f);
            }
            abs_emac_fb_t fb{};
            fb.pressure_pa = 5.0e6f;
            // the EMACs applied this period's command (they echo its stamp: the BCU's round trip)
            fb.cmd_stamp = static_cast<uint16_t>(c28x_dev.bcu.cnt.periods & 0xFFu);
            for (uint16_t i = 0; i < 2u; i++) {
                ASSERT_EQ(abs_encode_emac_fb(&fb, i, ctr, &f), ABS_MSG_OK);
                deliver(f);
            }
            abs_pilot_demand_t dem{};
            dem.demand_pa = 10.0e6f;
            ASSERT_EQ(abs_encode_pilot_demand(&dem, ctr, &f), ABS_MSG_OK);
            deliver(f);
            ctr = static_cast<uint16_t>((ctr + 1u) & 0xFu);
        }
        c28x_background_once();
        c28x_bcu_period();
        c28x_model_ecan_complete_tx();
        const bool rule = abs_bcu_fault_output(&c28x_dev.bcu);
        ASSERT_EQ(hal_fault_get(HAL_FAULT_BCU), rule) << k;
        ASSERT_EQ((c28x_model.gpiodata.GPBDAT & kBit(2)) != 0u, rule) << k;
        seen_on = seen_on || rule;
        seen_off = seen_off || !rule;
    }
    EXPECT_TRUE(seen_on);
    EXPECT_TRUE(seen_off);   // healthy braking between power-up and the loss
    EXPECT_NE(c28x_dev.bcu.status_word & ABS_STATUS_DEGRADED, 0u);
    EXPECT_TRUE(hal_fault_get(HAL_FAULT_BCU));

    // a refused set: the built-in set runs, the output stays asserted
    c28x_model_reset();
    c28x_device_reset();
    abs_bcu_params_t p;
    abs_bcu_default_params(&p, ABS_ALG_NSMCR);
    p.lambda_p = p.lambda_d;
    ASSERT_TRUE(c28x_bcu_unit_init(&p));
    EXPECT_FALSE(c28x_dev.bcu_ok);
    for (uint32_t k = 0; k < 5u; k++) {
        c28x_background_once();
        c28x_bcu_period();
        c28x_model_ecan_complete_tx();
        EXPECT_TRUE(hal_fault_get(HAL_FAULT_BCU));
    }
}

} // namespace
