# SocketCAN in a VM (label vm; docs/hil.md "SocketCAN in a VM"). The kernels of
# the build machines have no CAN, so abs-bcu and abs-plant run over vcan0 inside
# QEMU (TCG) with Debian's stock kernel, booted by hil/vm/abs_vm.py.
#
# The VM runs this tree's abs-bcu, abs-plant and abs-sim (the host preset is
# optimised at -O2: one 1 ms period costs the guest about 0.16 ms of its
# instruction clock, docs/hil.md "Guest time"), and the lockstep record is
# compared with this tree's abs-sim.
if(ABS_SANITIZE OR NOT TARGET abs-bcu OR NOT TARGET abs-plant)
  return()
endif()

add_subdirectory(${PROJECT_SOURCE_DIR}/hil/vm ${CMAKE_BINARY_DIR}/hil/vm)

set(vm_cmd ${ABS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vm_tests.py
    --src ${PROJECT_SOURCE_DIR}
    --build ${CMAKE_BINARY_DIR}
    --out ${CMAKE_CURRENT_BINARY_DIR}/out
    --cache ${PROJECT_SOURCE_DIR}/build/vm-cache
    --tool $<TARGET_FILE:abs-vm-tool>)

# the kernel fetched (apt-get download) and its vmlinux extracted first, beside other tests:
# network and disk, about 20 s on a fresh machine, otherwise inside the first serial VM test
add_test(NAME vm.kernel COMMAND ${vm_cmd} kernel)
set_tests_properties(vm.kernel PROPERTIES LABELS vm TIMEOUT 600 FIXTURES_SETUP vm_kernel)

add_test(NAME vm.smoke COMMAND ${vm_cmd} smoke)
set_tests_properties(vm.smoke PROPERTIES LABELS vm TIMEOUT 180 RUN_SERIAL ON FIXTURES_REQUIRED vm_kernel)

# boot + lockstep + real time: must finish in 180 s (checked inside, a second
# boot included); alone on the machine. The guest's clock is its instruction
# count (docs/hil.md "Guest time"), so host load slows it but cannot make it late.
add_test(NAME vm.run COMMAND ${vm_cmd} run)
set_tests_properties(vm.run PROPERTIES LABELS vm TIMEOUT 240 RUN_SERIAL ON FIXTURES_SETUP vm_run FIXTURES_REQUIRED vm_kernel)

# the same real-time run with one host core kept busy by another process
add_test(NAME vm.realtime_busy_core COMMAND ${vm_cmd} realtime_busy_core)
set_tests_properties(vm.realtime_busy_core PROPERTIES LABELS vm TIMEOUT 240 RUN_SERIAL ON FIXTURES_REQUIRED vm_kernel)

# issue 15: abs-bcu --no-harness against abs-plant --free-running over vcan0, a boot of its own;
# only a valid run counts, one more boot within the same 180 s budget otherwise (as vm.run)
add_test(NAME vm.free_running COMMAND ${vm_cmd} free_running)
set_tests_properties(vm.free_running PROPERTIES LABELS vm TIMEOUT 240 RUN_SERIAL ON FIXTURES_REQUIRED vm_kernel)

# issue 16: python-can's stock socketcan interface in the VM (the host's root over virtio-9p, the
# venv's python in a chroot of it) logs a lockstep run to BLF and ASC, then can.player plays 1000
# periods into a fresh abs-bcu; the Python logger under TCG sets the pace: 38-135 s on this machine
# (135 s beside a busy core), within the 240 s budget checked inside
add_test(NAME vm.python_can COMMAND ${vm_cmd} python_can)
set_tests_properties(vm.python_can PROPERTIES LABELS vm TIMEOUT 300 RUN_SERIAL ON FIXTURES_REQUIRED vm_kernel)

# abs_vm.py refuses bad options with exit 2 before it boots anything (about 2 s)
add_test(NAME vm.bad_options COMMAND ${vm_cmd} bad_options)
set_tests_properties(vm.bad_options PROPERTIES LABELS vm TIMEOUT 120)

# replay_candump: abs-replay (docs/hil.md) of the lockstep candump log into a fresh firmware
foreach(case lockstep_matches_sim realtime_distance candump_decodes replay_candump_lockstep replay_candump_realtime)
  add_test(NAME vm.${case} COMMAND ${vm_cmd} ${case})
  set_tests_properties(vm.${case} PROPERTIES LABELS vm TIMEOUT 120 FIXTURES_REQUIRED vm_run)
endforeach()
# the real-time log cannot be replayed when an answer came outside its period: skipped with the counts
# (allowed by tests/skip_allowlist.txt under answers-outside-period), never passed
set_tests_properties(vm.replay_candump_realtime PROPERTIES SKIP_RETURN_CODE 77)
