// SPDX-License-Identifier: GPL-2.0-or-later
// The plotting layer of the CLI: include this one header.
//   figure.hpp    Figure / Panel / Heatmap / Line / Markers, stacked(), side_by_side(),
//                 engine_order_lines()
//   render.hpp    render_png(), render_svg(), compute_layout()
//   colormap.hpp  viridis, magma, grey
//   ticks.hpp     1-2-5 and log ticks
// See docs/plots.md.
#pragma once

#include "sift/plot/colormap.hpp"
#include "sift/plot/figure.hpp"
#include "sift/plot/render.hpp"
#include "sift/plot/ticks.hpp"
