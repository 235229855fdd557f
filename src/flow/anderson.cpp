#include "freeflight/flow/anderson.hpp"

#include "kernels.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace freeflight::flow {

AndersonMixer::AndersonMixer(int depth, std::size_t n, std::vector<Segment> segments, int ids,
                             std::size_t replicated_begin)
    : m_depth(std::max(depth, 1)),
      m_dF(static_cast<std::size_t>(m_depth)),
      m_dG(static_cast<std::size_t>(m_depth)),
      m_gram(Eigen::MatrixXd::Zero(m_depth, m_depth)) {
  restart(n, std::move(segments), ids, replicated_begin);
}

void AndersonMixer::restart(std::size_t n, std::vector<Segment> segments, int ids, std::size_t replicated_begin) {
  m_n = n, m_segments = std::move(segments), m_ids = ids, m_replicated = std::min(replicated_begin, n);
  // Resized within their storage, not cleared (a column is read only after it has been written); grown with
  // a margin of 1/16, since the count of solved points moves a little from step to step.
  auto fit = [n](auto& v) {
    if (v.capacity() < n) {
      std::remove_reference_t<decltype(v)> fresh;
      fresh.reserve(n + n / 16);
      v.swap(fresh);
    }
    v.resize(n);
  };
  for (auto& v : m_dF) fit(v);
  for (auto& v : m_dG) fit(v);
  fit(m_f_prev), fit(m_g_prev);
  m_count = 0, m_next = 0, m_newest = -1, m_restarts = 0, m_have_prev = false, m_smallest = 0.0;
}

namespace {

/// sum a b and sum a f over [0, n) in 8 lanes (each lane's sum in order, so vectorised and scalar code give
/// the same bits), then the lanes in order: the same bits for the same n wherever it runs.
FREEFLIGHT_HOT_LOOPS void two_dots(const float* __restrict a, const float* __restrict b, const double* __restrict f,
                                   std::size_t n, double& ab, double& af) {
  constexpr int L = 8;
  double p[L] = {}, q[L] = {};
  std::size_t i = 0;
  for (; i + L <= n; i += L) {
    double x[L], y[L];
    for (int l = 0; l < L; ++l) x[l] = static_cast<double>(a[i + l]), y[l] = static_cast<double>(b[i + l]);
    for (int l = 0; l < L; ++l) p[l] += x[l] * y[l];
    for (int l = 0; l < L; ++l) q[l] += x[l] * f[i + l];
  }
  for (; i < n; ++i) p[0] += double(a[i]) * double(b[i]), q[0] += double(a[i]) * f[i];
  ab = af = 0.0;
  for (int l = 0; l < L; ++l) ab += p[l], af += q[l];
}

FREEFLIGHT_HOT_LOOPS double self_dot(const double* __restrict f, std::size_t n) {
  constexpr int L = 8;
  double p[L] = {};
  std::size_t i = 0;
  for (; i + L <= n; i += L)
    for (int l = 0; l < L; ++l) p[l] += f[i + l] * f[i + l];
  for (; i < n; ++i) p[0] += f[i] * f[i];
  double s = 0.0;
  for (int l = 0; l < L; ++l) s += p[l];
  return s;
}

/// g -= ga dg over [0, n) (no reduction: vectorised as it stands).
FREEFLIGHT_HOT_LOOPS void subtract(double* __restrict g, const float* __restrict dg, double ga, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) g[i] -= ga * static_cast<double>(dg[i]);
}

/// The newest differences and the previous iterate's f and g in one pass.
FREEFLIGHT_HOT_LOOPS void differences(const double* __restrict g, const double* __restrict x, double* __restrict f_prev,
                                      double* __restrict g_prev, float* __restrict df, float* __restrict dg,
                                      std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const double f = g[i] - x[i];
    df[i] = static_cast<float>(f - f_prev[i]), dg[i] = static_cast<float>(g[i] - g_prev[i]);
    f_prev[i] = f, g_prev[i] = g[i];
  }
}

}  // namespace

std::vector<double> AndersonMixer::products(const std::vector<double>& f, const Reduce& reduce) const {
  const int width = 2 * m_count + 1;
  const float* dn = m_dF[static_cast<std::size_t>(m_newest < 0 ? 0 : m_newest)].data();
  // Chunks small enough that the newest column's and f's stay in cache while every column streams past once.
  constexpr std::size_t kChunk = 1024;
  auto sums_over = [&](std::size_t begin, std::size_t end, double* out) {
    for (std::size_t c0 = begin; c0 < end; c0 += kChunk) {
      const std::size_t c1 = std::min(end, c0 + kChunk);
      for (int a = 0; a < m_count; ++a) {
        double s1 = 0.0, s2 = 0.0;
        two_dots(m_dF[static_cast<std::size_t>(a)].data() + c0, dn + c0, f.data() + c0, c1 - c0, s1, s2);
        out[a] += s1, out[m_count + a] += s2;
      }
      out[2 * m_count] += self_dot(f.data() + c0, c1 - c0);
    }
  };
  std::vector<double> slots(static_cast<std::size_t>(width) * static_cast<std::size_t>(m_ids), 0.0);
  for (const Segment& s : m_segments) sums_over(s.begin, s.end, slots.data() + static_cast<std::size_t>(width * s.id));
  std::vector<double> total = reduce(slots, width);
  sums_over(m_replicated, m_n, total.data());
  return total;
}

void AndersonMixer::mix(const std::vector<double>& x, std::vector<double>& g, const Reduce& reduce) {
  if (m_have_prev) {
    const int s = m_next;
    differences(g.data(), x.data(), m_f_prev.data(), m_g_prev.data(), m_dF[static_cast<std::size_t>(s)].data(),
                m_dG[static_cast<std::size_t>(s)].data(), m_n);
    m_next = (s + 1) % m_depth, m_count = std::min(m_count + 1, m_depth), m_newest = s;
  } else {
    for (std::size_t i = 0; i < m_n; ++i) m_f_prev[i] = g[i] - x[i], m_g_prev[i] = g[i];
  }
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
  constexpr std::size_t kChunk = 1024;
  for (std::size_t c0 = 0; c0 < m_n; c0 += kChunk) {
    const std::size_t c1 = std::min(m_n, c0 + kChunk);
    for (int a = 0; a < m; ++a) subtract(g.data() + c0, m_dG[static_cast<std::size_t>(a)].data() + c0, gamma(a), c1 - c0);
  }
}

}  // namespace freeflight::flow
