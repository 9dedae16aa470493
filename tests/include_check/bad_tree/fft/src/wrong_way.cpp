// Fixture: fft must not include hht.
#include "sift/hht/emd.hpp"
