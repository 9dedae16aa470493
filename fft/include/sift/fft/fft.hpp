// SPDX-License-Identifier: GPL-2.0-or-later
// Umbrella header of sift::fft: plans, windows, analytic signal, STFT/ISTFT, Welch, peaks.
#pragma once

#include "sift/fft/hilbert.hpp"
#include "sift/fft/peaks.hpp"
#include "sift/fft/plan.hpp"
#include "sift/fft/psd.hpp"
#include "sift/fft/stft.hpp"
#include "sift/fft/window.hpp"
