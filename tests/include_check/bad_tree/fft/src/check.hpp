// Fixture for ContractHelpersAgreeCatchesDrift: a module helper that has drifted from hht's.
#pragma once
namespace sift::fft::detail {
inline int precision() { return 10; }
}  // namespace sift::fft::detail
