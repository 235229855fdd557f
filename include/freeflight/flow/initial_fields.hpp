// Analytic initial fields of the flow validation cases (non-dimensional).
#pragma once

#include "freeflight/flow/flux.hpp"

namespace freeflight::flow {

/// The 2-D Taylor-Green vortex at t = 0 on a 2 pi-periodic box: u = sin x cos y, v = -cos x sin y,
/// w = 0, p = (cos 2x + cos 2y) / 4.
State taylor_green_vortex(const Vec3& x);

}  // namespace freeflight::flow
