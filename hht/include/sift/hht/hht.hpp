// SPDX-License-Identifier: GPL-2.0-or-later
// Umbrella header of sift::hht.
#pragma once

#include "sift/hht/blockwise.hpp"
#include "sift/hht/decomposition.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/extrema.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/interpolation.hpp"
#include "sift/hht/options.hpp"
#include "sift/hht/presets.hpp"
#include "sift/hht/spectrum.hpp"
