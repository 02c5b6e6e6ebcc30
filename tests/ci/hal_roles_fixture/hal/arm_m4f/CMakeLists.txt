add_executable(pil pil.c
  ${PROJECT_SOURCE_DIR}/hal/linux/src/frames.c)
