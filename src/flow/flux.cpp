#include "freeflight/flow/flux.hpp"

#include <cmath>

namespace freeflight::flow {

State inviscid_flux(const State& q, const FaceMetric& m, double beta) {
  const Vec3 u(q[1], q[2], q[3]);
  const double theta = m.k.dot(u), U = theta + m.kt;
  return State(beta * theta, u.x() * U + m.k.x() * q[0], u.y() * U + m.k.y() * q[0], u.z() * U + m.k.z() * q[0]);
}

Jacobian flux_jacobian(const State& q, const FaceMetric& m, double beta) {
  const Vec3 u(q[1], q[2], q[3]);
  const double U = m.k.dot(u) + m.kt;
  Jacobian A = Jacobian::Zero();
  A(0, 1) = beta * m.k.x(), A(0, 2) = beta * m.k.y(), A(0, 3) = beta * m.k.z();
  for (int r = 0; r < 3; ++r) {
    A(r + 1, 0) = m.k[r];
    for (int c = 0; c < 3; ++c) A(r + 1, c + 1) = u[r] * m.k[c] + (r == c ? U : 0.0);
  }
  return A;
}

double spectral_radius(const State& q, const FaceMetric& m, double beta) {
  const double U = m.k.dot(Vec3(q[1], q[2], q[3])) + m.kt;
  const double mid = U - 0.5 * m.kt;
  return std::abs(mid) + std::sqrt(mid * mid + beta * m.k.squaredNorm());
}

State roe_dissipation(const State& qb, const FaceMetric& m, double beta, const State& dq) {
  const Vec3 u(qb[1], qb[2], qb[3]);
  const double theta = m.k.dot(u), U = theta + m.kt, k2 = m.k.squaredNorm();
  const double mid = U - 0.5 * m.kt, c = std::sqrt(mid * mid + beta * k2);
  // Acoustic right/left eigenvectors (method.md A.2; left ones derived from l A = lambda l):
  // r = (beta (lambda - U), beta k + u lambda), l = (|k|^2 / lambda, k).
  State out = std::abs(U) * dq;  // the vortical part, corrected below by removing the acoustic projection
  for (double lambda : {mid + c, mid - c}) {
    State r;
    r << beta * (lambda - U), beta * m.k.x() + u.x() * lambda, beta * m.k.y() + u.y() * lambda,
        beta * m.k.z() + u.z() * lambda;
    const double l0 = k2 / lambda;
    const double lr = l0 * r[0] + m.k.dot(r.tail<3>());
    const double ldq = l0 * dq[0] + m.k.dot(dq.tail<3>());
    out += (std::abs(lambda) - std::abs(U)) * (ldq / lr) * r;
  }
  return out;
}

State roe_flux(const State& qL, const State& qR, const FaceMetric& m, double beta) {
  const State qb = 0.5 * (qL + qR);
  return 0.5 * (inviscid_flux(qL, m, beta) + inviscid_flux(qR, m, beta)) - 0.5 * roe_dissipation(qb, m, beta, qR - qL);
}

}  // namespace freeflight::flow
