# Host tools: abs-sim (in-process closed loop), comparison, HIL harness.
