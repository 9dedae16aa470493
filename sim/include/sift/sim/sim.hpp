// SPDX-License-Identifier: GPL-2.0-or-later
// Umbrella header of sift::sim.
#pragma once

#include "sift/sim/drive.hpp"
#include "sift/sim/dual_clutch.hpp"
#include "sift/sim/modes.hpp"
#include "sift/sim/network.hpp"
#include "sift/sim/road_load.hpp"
#include "sift/sim/simulate.hpp"
