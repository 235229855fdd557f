// Restarted GMRES with right preconditioning on flat vectors (Saad & Schultz 1986; Saad, "Iterative
// Methods for Sparse Linear Systems", 2nd ed., alg. 9.5): the linear solver of the Newton-Krylov
// sub-iterations (docs/method.md, "The fly's step"). The operator, the preconditioner and the inner
// product come from the caller, so the same solver serves one block, overset blocks and (through a
// summed dot product) a decomposed block.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace freeflight::flow {

/// What GMRES needs of the system A x = b: y = A x, z = M^-1 v (an approximate inverse) and the inner
/// product (summed over ranks by the caller when the vector is distributed).
struct KrylovOperators {
  std::function<void(const std::vector<double>&, std::vector<double>&)> apply;
  std::function<void(const std::vector<double>&, std::vector<double>&)> precondition;
  std::function<double(const std::vector<double>&, const std::vector<double>&)> dot;
};

struct KrylovParams {
  int restart = 20;              ///< Krylov vectors kept before a restart
  int max_iterations = 20;       ///< applications of A (restarts included)
  double relative_tolerance = 1e-2;  ///< stop when |b - A x| <= this * |b|
};

struct KrylovResult {
  int iterations = 0;      ///< applications of A
  double initial_norm = 0.0, final_norm = 0.0;  ///< |b| and |b - A x| (the Arnoldi estimate)
  bool converged = false;
};

/// Solves A x = b from x = 0 by GMRES(restart) with right preconditioning (A M^-1 u = b, x = M^-1 u):
/// the residual minimised is that of the unpreconditioned system, in the caller's inner product.
/// `x` is resized to b's size.
KrylovResult gmres(const KrylovOperators& ops, const std::vector<double>& b, std::vector<double>& x,
                   const KrylovParams& params);

}  // namespace freeflight::flow
