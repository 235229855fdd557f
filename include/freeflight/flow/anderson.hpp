// Anderson acceleration of a fixed-point iteration x <- G(x) (Anderson 1965; Walker & Ni, SIAM J. Numer.
// Anal. 49, 2011, "type II"): the overset system's sub-iterations (docs/method.md, "Anderson acceleration").
// From the last m differences of the iterates' images, dG_a = g_(a+1) - g_a, and of their residuals,
// dF_a = f_(a+1) - f_a (f = G(x) - x), the next iterate is g - dG gamma with gamma the least-squares
// solution of dF gamma = f. For a linear map this is GMRES on the fixed-point equation; it needs no
// Jacobian and one application of G per iteration.
//
// The vectors are the caller's packed unknowns. Their dot products are summed per segment (the caller's
// tiles) and handed to the caller's `reduce`, which combines the segments' sums in a fixed order, so the
// mix is the same bits however the segments are spread over the ranks; the tail from `replicated_begin`
// on holds values every rank has alike (added once, after the reduction).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Dense>

namespace freeflight::flow {

class AndersonMixer {
 public:
  /// `slots` holds `width` partial sums per segment id (0 .. ids - 1; zero for the segments of other
  /// ranks); returns the `width` totals, summed in id order (collective when the segments are spread).
  using Reduce = std::function<std::vector<double>(std::vector<double>& slots, int width)>;
  struct Segment {
    int id = 0;  ///< in [0, ids): where its sums go in the slots
    std::size_t begin = 0, end = 0;
  };
  /// depth >= 1 differences kept; n unknowns in the packed vectors.
  AndersonMixer(int depth, std::size_t n, std::vector<Segment> segments, int ids, std::size_t replicated_begin);

  /// Starts anew (an empty history) for another set of unknowns; the columns' storage is kept.
  void restart(std::size_t n, std::vector<Segment> segments, int ids, std::size_t replicated_begin);

  /// x: the iterate G was applied to; g: G(x) in, the next iterate out. The history is dropped (and g
  /// left as it is) when |f| grows past `kRestartGrowth` times the smallest |f| seen since the last drop.
  void mix(const std::vector<double>& x, std::vector<double>& g, const Reduce& reduce);
  /// The differences in use (0 .. depth) and the times the history was dropped.
  int columns() const { return m_count; }
  int restarts() const { return m_restarts; }

  /// Measured on the fly: with 100 a step whose mixes stalled (step 94 from the tethered snapshot at 75)
  /// ended at 6.9e-3 in max |div u|, with 2 at 1.6e-3; the other steps the same.
  static constexpr double kRestartGrowth = 2.0;

 private:
  /// Per segment and column a: dF_a . dF_new and dF_a . f, then f . f; reduced; the replicated tail added.
  std::vector<double> products(const std::vector<double>& f, const Reduce& reduce) const;

  int m_depth;
  std::size_t m_n;
  std::vector<Segment> m_segments;
  int m_ids;
  std::size_t m_replicated;
  /// A ring of `depth` columns, in single precision: they only steer the mix (its fixed point is G's), and
  /// streaming them is the mixer's cost.
  std::vector<std::vector<float>> m_dF, m_dG;
  std::vector<double> m_f_prev, m_g_prev;
  Eigen::MatrixXd m_gram;
  int m_count = 0, m_next = 0, m_newest = -1, m_restarts = 0;
  bool m_have_prev = false;
  double m_smallest = 0.0;
};

}  // namespace freeflight::flow
