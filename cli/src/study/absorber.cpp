// SPDX-License-Identifier: GPL-2.0-or-later
// PLACEHOLDER (being written)
#include "study/study.hpp"
namespace sift::cli::study {
void absorber_stage(Context& c) { c.report().paragraph("(not yet written)"); }
}  // namespace sift::cli::study
