// SPDX-License-Identifier: GPL-2.0-or-later
#pragma once

#include <mutex>

namespace sift::fft::detail {

/// The one process-wide mutex held around every FFTW planner call (plan creation, plan
/// destruction, wisdom import/export). FFTW's planner is not thread-safe; fftw_execute_* on
/// an existing plan is, so execution never takes this lock (FFTW manual, "Thread safety").
std::mutex& planner_mutex() noexcept;

}  // namespace sift::fft::detail
