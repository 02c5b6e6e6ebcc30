// Umbrella header of the host plant library.
#pragma once

#include "abs_plant/oracle.hpp"
#include "abs_plant/plant.hpp"
#include "abs_plant/plant_config.hpp"
#include "abs_plant/tyre.hpp"
