# abs-vm-tool: the static helper inside the SocketCAN VM's initramfs (vcan
# creation over rtnetlink, candump-format bus logger, CAN_RAW ping). Linked
# statically: the initramfs has only busybox. The runner is abs_vm.py.
add_executable(abs-vm-tool abs_vm_tool.c)
set_target_properties(abs-vm-tool PROPERTIES C_EXTENSIONS ON)
target_compile_options(abs-vm-tool PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
target_link_options(abs-vm-tool PRIVATE -static)
