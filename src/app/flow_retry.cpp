// A step taken again (sub-iterated coupling, solid.coupling_iterations): every tile's time levels and
// the connectivity kept before the step and put back, so that the moving blocks can be placed anew and
// the step repeated from the same start.
#include "freeflight/app/flow_system.hpp"

namespace freeflight::app {

void FlowSystem::keep_step_start() {
  StepStart& s = m_step_start;
  s.now.assign(m_local.size(), {}), s.before.assign(m_local.size(), {});
  s.levels.assign(m_local.size(), 0), s.time.assign(m_local.size(), 0.0);
  for (std::size_t t = 0; t < m_local.size(); ++t) {
    const flow::BlockSolver& solver = *m_local[t].solver;
    for (int c = 0; c < 4; ++c) s.now[t][c] = solver.real_values(0, c), s.before[t][c] = solver.real_values(1, c);
    s.levels[t] = solver.time_levels(), s.time[t] = solver.time();
  }
  s.conn = m_conn;
}

void FlowSystem::back_to_step_start() {
  const StepStart& s = m_step_start;
  for (std::size_t t = 0; t < m_local.size(); ++t) m_local[t].solver->restore(s.now[t], s.before[t], s.levels[t], s.time[t]);
  m_conn = s.conn;
  restored();
}

}  // namespace freeflight::app
