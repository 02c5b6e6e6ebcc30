#!/bin/sh
# PID 1 of the SocketCAN VM (hil/vm/abs_vm.py puts it in the initramfs as /init).
#
# Loads the CAN and virtio modules of the stock Debian kernel, creates vcan0,
# then either runs the CAN_RAW ping smoke test or, for each mode in $MODES, the
# HIL processes abs-bcu and abs-plant over SocketCAN with the command lines
# abs-hil uses, recording the bus with `abs-vm-tool candump`. Everything ends
# up in /out, which is written as a tar archive onto the raw results disk
# /dev/vda; the host reads it back. Progress lines start with "ABS-VM: ", the
# last line is "ABS-VM-END ok|fail", then the VM powers off.
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev 2>/dev/null
mkdir -p /tmp   # the initramfs root is writable; no tmpfs over /tmp, which may hold the source tree (a clone under /tmp)
mkdir -p /out

say() { echo "ABS-VM: $*"; }
up() { cut -d' ' -f1 /proc/uptime; }
finish() {
  if [ -b /dev/vda ]; then
    tar -cf /dev/vda -C /out . || echo "ABS-VM-FAIL: cannot write the results disk /dev/vda"
    sync
  fi
  echo "ABS-VM-END $1"
  poweroff -f
  sleep 10
}
fail() {
  echo "ABS-VM-FAIL: $*"
  finish fail
}
# show a process's messages on the console, prefixed
show() { [ -s "$2" ] && sed "s/^/ABS-VM: [$1] /" "$2"; }
# Ends the BCU ($bcu: brc = its exit status, or died:N if it ended first) and
# candump ($dump: drc).
stop_bcu_and_dump() {
  if kill -0 "$bcu" 2>/dev/null; then
    kill -TERM "$bcu"
    wait "$bcu"
    brc=$?
  else
    wait "$bcu"
    brc="died:$?"
  fi
  kill -TERM "$dump"
  wait "$dump"
  drc=$?
}

set -a
. /vm.conf
set +a
say "init uptime=$(up) kernel=$(uname -r) cpus=$(grep -c ^processor /proc/cpuinfo)"
echo "uptime_init=$(up)" >/out/vm-times.txt

while read -r m; do
  insmod "/lib/modules/$m" || fail "insmod $m failed"
done </modules.list
say "modules loaded: $(sed 's,.*/,,' /modules.list | tr '\n' ' ')"

i=0
while [ ! -b /dev/vda ]; do
  i=$((i + 1))
  [ "$i" -gt 100 ] && fail "no results disk /dev/vda (virtio_blk)"
  sleep 0.05
done
abs-vm-tool vcan-add "$IFACE" || fail "cannot create $IFACE"
say "clocksource $(cat /sys/devices/system/clocksource/clocksource0/current_clocksource)"
ip link show "$IFACE" >/out/iface.txt 2>&1

wait_file() {  # FILE [TRIES of 50 ms, default 100]
  i=0
  while [ ! -e "$1" ]; do
    i=$((i + 1))
    [ "$i" -gt "${2:-100}" ] && return 1
    sleep 0.05
  done
  return 0
}

if [ "$SMOKE" = 1 ]; then
  mkdir -p /out/smoke
  rm -f /tmp/ready
  abs-vm-tool pong "$IFACE" --rt 80 --ready /tmp/ready 2>/out/smoke/pong.err &
  pong=$!
  wait_file /tmp/ready || fail "pong did not start"
  say "smoke start uptime=$(up)"
  abs-vm-tool ping "$IFACE" "$PING_COUNT" --rt 80 >/out/smoke/ping.json 2>/out/smoke/ping.err
  rc=$?
  kill -TERM "$pong"
  wait "$pong"
  prc=$?
  say "smoke end uptime=$(up) ping=$rc pong=$prc $(cat /out/smoke/ping.json)"
  show ping /out/smoke/ping.err
  show pong /out/smoke/pong.err
  [ "$rc" = 0 ] && [ "$prc" = 0 ] || fail "CAN_RAW ping over $IFACE failed (ping $rc, pong $prc)"
  finish ok
fi

# The host's root filesystem, read-only over virtio-9p (abs_vm.py --python-can):
# the project venv's python runs in a chroot of it, so python-can and its
# dependencies need not be copied into the initramfs. The chroot gets its own
# /proc, /sys and /dev, and the host path of OUT (HOSTOUT, which exists on the
# host) is /out itself, so what python writes there lands in the results.
# While python waits for 9p the guest is idle and its clock (icount, sleep=off)
# jumps ahead: its uptime says nothing about python's start-up; the console's
# host timestamps do.
if [ "$HOSTROOT" = 1 ]; then
  mkdir -p /host
  mount -t 9p -o trans=virtio,version=9p2000.L,ro,cache=loose,msize=524288 hostroot /host ||
    fail "cannot mount the host's root filesystem (9p, tag hostroot)"
  mount -t proc proc /host/proc && mount -t sysfs sysfs /host/sys && mount -t devtmpfs devtmpfs /host/dev &&
    mount -o bind /out "/host$HOSTOUT" || fail "cannot prepare the chroot /host (proc, sys, dev, $HOSTOUT)"
  # inside the chroot: a venv's python is a symlink to the host's /usr/bin/python3
  chroot /host /bin/sh -c '[ -x "$1" ]' sh "$PYTHON" || fail "no python $PYTHON on the host's root filesystem"
  say "host root on /host (9p, read-only), python $PYTHON"
fi

if [ -n "$EXEC" ]; then
  say "exec: $EXEC"
  sh -c "$EXEC" 2>&1 | sed 's/^/ABS-VM: [exec] /'
fi

status=ok
for mode in $MODES; do
  d=/out/$mode
  mkdir -p "$d"
  # free_running: a BCU that knows nothing of the harness (no HIL_ACK, ticks
  # ignored, its own 1 ms clock) against the free-running plant (issue 15)
  case "$mode" in
    free_running) run_mode=realtime; bcu_extra=--no-harness; plant_extra=--free-running ;;
    *) run_mode=$mode; bcu_extra=; plant_extra= ;;
  esac
  rm -f /tmp/ready
  abs-vm-tool candump "$IFACE" "$d/bus.log" --rt "$LOG_PRIO" --ready /tmp/ready 2>"$d/candump.err" &
  dump=$!
  wait_file /tmp/ready || fail "the bus logger did not start"
  pyc=
  if [ "$PYCAN" = 1 ]; then
    # python-can's stock socketcan interface logs the bus to BLF and ASC (hil/vm/pycan_client.py)
    rm -f "$d/pycan.ready"
    plant_side=
    [ "$mode" = lockstep ] && [ "$PLAYER_PERIODS" -gt 0 ] &&
      plant_side="$HOSTOUT/$mode/pycan-plant.asc $PLAYER_PERIODS"
    # shellcheck disable=SC2086
    chroot /host "$PYTHON" "$PYCAN_CLIENT" log "$IFACE" "$HOSTOUT/$mode/pycan.blf" "$HOSTOUT/$mode/pycan.asc" \
      "$HOSTOUT/$mode/pycan.ready" $plant_side >"$d/pycan.json" 2>"$d/pycan.err" &
    pyc=$!
    i=0
    while [ ! -e "$d/pycan.ready" ]; do
      if ! kill -0 "$pyc" 2>/dev/null; then
        wait "$pyc"
        fail "the python-can client exited ($?) before its bus was open: $(tail -3 "$d/pycan.err" | tr '\n' ' ')"
      fi
      i=$((i + 1))
      [ "$i" -gt 6000 ] && fail "the python-can client did not open its bus: $(tail -3 "$d/pycan.err" | tr '\n' ' ')"
      sleep 0.05
    done
    say "python-can client on $IFACE: $(cat "$d/pycan.ready")"
  fi
  t0=$(up)
  say "start mode=$mode uptime=$t0"
  # the command lines of abs-hil (hil/abs_hil/abs_hil_main.cpp), minus --progress:
  # the BCU is given the parameter file the rig writes for the scenario's BCU;
  # the plant waits 2 s (not 0.5 s) in lockstep before it re-sends a period
  # shellcheck disable=SC2086
  abs-plant "$SCENARIO" --write-bcu-params "$d/bcu_params.toml" $ALGARGS 2>"$d/params.err" ||
    fail "abs-plant --write-bcu-params: $(tail -3 "$d/params.err" | tr '\n' ' ')"
  # shellcheck disable=SC2086
  abs-bcu "$d/bcu_params.toml" --transport socketcan --mode "$run_mode" --iface "$IFACE" $ALGARGS $bcu_extra \
    2>"$d/bcu.err" &
  bcu=$!
  # shellcheck disable=SC2086
  abs-plant "$SCENARIO" --transport socketcan --mode "$run_mode" --iface "$IFACE" $ALGARGS $plant_extra \
    --json "$d/record.json" --trace "$d/trace.csv" --summary "$d/summary.txt" --timing "$d/timing.json" $PLANTARGS \
    --timeout-ms 2000 2>"$d/plant.err"
  prc=$?
  stop_bcu_and_dump
  pycrc=0
  if [ -n "$pyc" ]; then
    # it drains what is still queued, then closes its files
    kill -TERM "$pyc"
    wait "$pyc"
    pycrc=$?
    say "python-can client: exit $pycrc; $(cat "$d/pycan.json")"
    show python-can "$d/pycan.err"
    [ "$pycrc" = 0 ] || { echo "ABS-VM-FAIL: the python-can client on $IFACE failed (exit $pycrc)"; status=fail; }
  fi
  t1=$(up)
  echo "uptime_${mode}_start=$t0" >>/out/vm-times.txt
  echo "uptime_${mode}_end=$t1" >>/out/vm-times.txt
  say "end mode=$mode uptime=$t1 plant=$prc bcu=$brc candump=$drc"
  show abs-plant "$d/plant.err"
  show abs-bcu "$d/bcu.err"
  show candump "$d/candump.err"
  if [ "$prc" != 0 ] || [ "$brc" != 0 ] || [ "$drc" != 0 ]; then
    echo "ABS-VM-FAIL: $mode run over $IFACE failed (abs-plant $prc, abs-bcu $brc, candump $drc)"
    status=fail
  fi
done

# python -m can.player (stock socketcan interface) plays the lockstep run's
# plant-side frames of its first PLAYER_PERIODS periods into a fresh abs-bcu;
# the bus is recorded again, and the host compares the BCU's answers with the
# run's (tests/vm/vm_tests.py python_can)
if [ "$PYCAN" = 1 ] && [ "$PLAYER_PERIODS" -gt 0 ] && [ -s /out/lockstep/pycan-plant.asc ]; then
  p=/out/player
  mkdir -p "$p"
  rm -f /tmp/ready
  abs-vm-tool candump "$IFACE" "$p/bus.log" --rt "$LOG_PRIO" --ready /tmp/ready 2>"$p/candump.err" &
  dump=$!
  wait_file /tmp/ready || fail "the bus logger did not start"
  # shellcheck disable=SC2086
  abs-bcu /out/lockstep/bcu_params.toml --transport socketcan --mode lockstep --iface "$IFACE" $ALGARGS 2>"$p/bcu.err" &
  bcu=$!
  sleep 0.5
  say "player start uptime=$(up)"
  chroot /host "$PYTHON" -m can.player -i socketcan -c "$IFACE" --ignore-timestamps -g 0 \
    "$HOSTOUT/lockstep/pycan-plant.asc" >"$p/player.out" 2>"$p/player.err"
  plrc=$?
  sleep 0.5  # guest time: the BCU answers what is still queued
  stop_bcu_and_dump
  say "player end uptime=$(up) can.player=$plrc bcu=$brc candump=$drc"
  show can.player "$p/player.err"
  show abs-bcu "$p/bcu.err"
  show candump "$p/candump.err"
  if [ "$plrc" != 0 ] || [ "$brc" != 0 ] || [ "$drc" != 0 ]; then
    echo "ABS-VM-FAIL: can.player into abs-bcu over $IFACE failed (can.player $plrc, abs-bcu $brc, candump $drc)"
    status=fail
  fi
fi
echo "uptime_done=$(up)" >>/out/vm-times.txt
dmesg >/out/dmesg.txt
finish "$status"
