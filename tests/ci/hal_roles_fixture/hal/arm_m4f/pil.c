#include "c28x/pil_port.h"
#include "c28x_shim.h"
