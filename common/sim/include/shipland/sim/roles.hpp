// The four roles of the landing system (sim/role.hpp says what they share), for what composes
// them all: the simulator, the role state, the tests.
#pragma once

#include "shipland/sim/controller_role.hpp"
#include "shipland/sim/observer_role.hpp"
#include "shipland/sim/plant_role.hpp"
#include "shipland/sim/role.hpp"
#include "shipland/sim/vessel_role.hpp"
