#include "freeflight/flow/anderson.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace freeflight::flow {

AndersonMixer::AndersonMixer(int depth, std::size_t n, std::vector<Segment> segments, int ids,
                             std::size_t replicated_begin)
    : m_depth(std::max(depth, 1)),
      m_n(n),
      m_segments(std::move(segments)),
      m_ids(ids),
      m_replicated(std::min(replicated_begin, n)),
      m_dF(static_cast<std::size_t>(m_depth), std::vector<double>(n)),
      m_dG(static_cast<std::size_t>(m_depth), std::vector<double>(n)),
      m_f_prev(n),
      m_g_prev(n),
      m_f(n),
      m_gram(Eigen::MatrixXd::Zero(m_depth, m_depth)) {}

std::vector<double> AndersonMixer::products(const std::vector<double>& f, const Reduce& reduce) const {
  const int width = 2 * m_count + 1;
  const double* dn = m_dF[static_cast<std::size_t>(m_newest < 0 ? 0 : m_newest)].data();
  auto sums_over = [&](std::size_t begin, std::size_t end, double* out) {
    for (int a = 0; a < m_count; ++a) {
      const double* da = m_dF[static_cast<std::size_t>(a)].data();
      double s1 = 0.0, s2 = 0.0;
      for (std::size_t i = begin; i < end; ++i) s1 += da[i] * dn[i], s2 += da[i] * f[i];
      out[a] += s1, out[m_count + a] += s2;
    }
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += f[i] * f[i];
    out[2 * m_count] += s;
  };
  std::vector<double> slots(static_cast<std::size_t>(width) * static_cast<std::size_t>(m_ids), 0.0);
  for (const Segment& s : m_segments) sums_over(s.begin, s.end, slots.data() + static_cast<std::size_t>(width * s.id));
  std::vector<double> total = reduce(slots, width);
  sums_over(m_replicated, m_n, total.data());
  return total;
}

void AndersonMixer::mix(const std::vector<double>& x, std::vector<double>& g, const Reduce& reduce) {
  for (std::size_t i = 0; i < m_n; ++i) m_f[i] = g[i] - x[i];
  if (m_have_prev) {
    const int s = m_next;
    double* df = m_dF[static_cast<std::size_t>(s)].data();
    double* dg = m_dG[static_cast<std::size_t>(s)].data();
    for (std::size_t i = 0; i < m_n; ++i) df[i] = m_f[i] - m_f_prev[i], dg[i] = g[i] - m_g_prev[i];
    m_next = (s + 1) % m_depth, m_count = std::min(m_count + 1, m_depth), m_newest = s;
  }
  std::swap(m_f_prev, m_f);
  std::copy(g.begin(), g.end(), m_g_prev.begin());
  m_have_prev = true;
  const std::vector<double> sums = products(m_f_prev, reduce);
  const double ff = sums[static_cast<std::size_t>(2 * m_count)];
  if (m_smallest == 0.0 || ff < m_smallest) m_smallest = ff;
  if (ff > kRestartGrowth * kRestartGrowth * m_smallest) {  // the mixes have gone astray: start again from g
    m_count = 0, m_next = 0, m_newest = -1, m_smallest = ff, ++m_restarts;
    return;
  }
  const int m = m_count;
  if (m == 0) return;
  for (int a = 0; a < m; ++a) m_gram(a, m_newest) = m_gram(m_newest, a) = sums[static_cast<std::size_t>(a)];
  Eigen::MatrixXd A = m_gram.topLeftCorner(m, m);
  Eigen::VectorXd r(m);
  for (int a = 0; a < m; ++a) r(a) = sums[static_cast<std::size_t>(m + a)];
  A.diagonal().array() += 1e-12 * std::max(A.trace(), 1e-300);  // keeps nearly dependent columns solvable
  const Eigen::VectorXd gamma = A.ldlt().solve(r);
  for (std::size_t i = 0; i < m_n; ++i) {
    double c = 0.0;
    for (int a = 0; a < m; ++a) c += gamma(a) * m_dG[static_cast<std::size_t>(a)][i];
    g[i] -= c;
  }
}

}  // namespace freeflight::flow
