// Alexander's 2-stage, L-stable, stiffly accurate SDIRK method (R. Alexander, SIAM J. Numer.
// Anal. 14 (1977) 1006): γ = 1 − 1/√2, c = (γ, 1), b = (1 − γ, γ). The stiff damper models
// (hyperbolic_tangent.cc, bmm_damper.cc) advance their internal states with it.
#pragma once

#include <cmath>

namespace rths::dampers {

inline const double kSdirk2Gamma = 1.0 - 1.0 / std::sqrt(2.0);

}  // namespace rths::dampers
