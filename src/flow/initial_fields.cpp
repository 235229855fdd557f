#include "freeflight/flow/initial_fields.hpp"

#include <cmath>

namespace freeflight::flow {

State taylor_green_vortex(const Vec3& x) {
  return State(0.25 * (std::cos(2 * x.x()) + std::cos(2 * x.y())), std::sin(x.x()) * std::cos(x.y()),
               -std::cos(x.x()) * std::sin(x.y()), 0.0);
}

}  // namespace freeflight::flow
