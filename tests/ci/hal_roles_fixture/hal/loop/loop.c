#include "hal_linux/frames.h"
