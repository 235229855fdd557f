// The choice of a case's run kind.
#include "freeflight/app/run_kinds.hpp"

#include "freeflight/config/options.hpp"

namespace freeflight::app {

std::unique_ptr<RunKind> make_run_kind(const config::CaseConfig& c, const config::Derived& d,
                                       std::vector<grid::Block> blocks) {
  const config::CaseType type = config::case_type(c);
  const bool fluid = c.dynamics && config::aerodynamics(*c.dynamics) == config::Aerodynamics::kCfd;
  if (type == config::CaseType::kFlow) return make_flow_run(c, d, std::move(blocks));
  if (type == config::CaseType::kSolid) return make_solid_run(c, d, std::move(blocks));
  if (type == config::CaseType::kFlier && fluid) return make_flier_run(c, d, std::move(blocks));
  return make_rigid_body_run(c, d, blocks);
}

}  // namespace freeflight::app
