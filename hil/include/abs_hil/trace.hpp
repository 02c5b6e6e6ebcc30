// The trace CSV of a braking run, written by abs-sim and abs-plant alike
// (the lockstep test compares the two files byte for byte).
#pragma once

#include <ostream>

#include "abs_plant/plant.hpp"

namespace abs_hil {

// What the BCU reports of one wheel channel in a period (abs-sim reads it from
// the firmware's abs_bcu_t, abs-plant from the BCU's LCM telemetry).
struct TraceBcuSignals {
  double lambda_ref = 0, x2d_pa = 0, u_radps = 0, d1_hat = 0, d2_hat = 0, f1 = 0, g1 = 0;
  bool triggered = false;
  int mode = 0;
};

// Header: t,V,s,ax,demand (the pilot's pedal demand, Pa),caution (the cockpit caution of the last BCU_STATUS, 0/1) then per wheel w: w,slip,mu,P,cmd,lambda_ref,x2d,u,trig,d1_hat,d2_hat,d1_true,d2_true,mode.
void write_trace_header(std::ostream& o, int n_wheels);

// One row. held: the motor-speed commands the EMACs hold; sig: one entry per
// wheel, or nullptr when the BCU's signals of this period are not known (the
// BCU columns are then empty). g2 = c_b L_0 / (2 pi) for the true d_2.
// d1_true, d2_true are the lumped disturbances of eq. (12) as the BCU's nominal
// model sees them: d1 = dlambda/dt - (f1 + g1 P), d2 = dP/dt - g2 w_m.
void write_trace_row(std::ostream& o, const abs_plant::PlantState& st, int n_wheels, const double* held,
                     const TraceBcuSignals* sig, double g2, bool caution);

// The progress of a stop on stderr, every 10 % of the speed lost: one updating
// line on a terminal, else one line "progress t=... V=... s=..." each time
// (abs-hil reads those from abs-plant and draws them itself). end_progress
// finishes the updating line.
void show_progress(int& last_decile, const abs_plant::PlantState& st, double v0);
void end_progress();

}  // namespace abs_hil
