// Fixture for ContractHelpersAgreeCatchesDrift: a module helper that has drifted from fft's.
#pragma once
namespace sift::hht::detail {
inline int precision() { return 17; }
}  // namespace sift::hht::detail
