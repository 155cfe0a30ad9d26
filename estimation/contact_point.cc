#include "estimation/contact_point.h"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace crashlab::estimation {

std::optional<Estimate> FitAngularRate(const core::VehicleTrack& track, double from_s, double to_s,
                                       double z) {
  std::vector<double> t, h;
  for (std::size_t k = 0; k < track.points.size(); ++k) {
    const double tk = track.points[k].t_s;
    if (tk < from_s || tk > to_s || std::isnan(track.heading_rad[k])) continue;
    if (k < track.heading_is_axis.size() && !track.heading_is_axis[k]) continue;
    double heading = track.heading_rad[k];
    if (!h.empty()) heading = h.back() + std::remainder(heading - h.back(), 2.0 * M_PI);
    t.push_back(tk);
    h.push_back(heading);
  }
  const std::size_t n = t.size();
  if (n < 3) return std::nullopt;
  double mt = 0, mh = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mt += t[k] / n;
    mh += h[k] / n;
  }
  double stt = 0, sth = 0;
  for (std::size_t k = 0; k < n; ++k) {
    stt += (t[k] - mt) * (t[k] - mt);
    sth += (t[k] - mt) * (h[k] - mh);
  }
  if (!(stt > 0)) return std::nullopt;
  const double omega = sth / stt;
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = h[k] - (mh + omega * (t[k] - mt));
    ss += r * r;
  }
  // The scatter, never below a 0.01 degree reading resolution.
  const double sigma_h = std::max(std::sqrt(ss / static_cast<double>(n - 2)), 1.7e-4);
  return MakeEstimate(omega, sigma_h / std::sqrt(stt), z);
}

namespace {

// x = [va(2), vb(2), va'(2), vb'(2), wa, wb, wa', wb'] -> [restitution, energy lost,
// normal x, normal y].
Eigen::Vector4d Quantities(const Eigen::Matrix<double, 12, 1>& x, const std::array<double, 2>& m,
                           const std::array<double, 2>& inertia) {
  const double jx = m[1] * (x[6] - x[2]), jy = m[1] * (x[7] - x[3]);  // on b
  const double j = std::hypot(jx, jy);
  const double nx = jx / j, ny = jy / j;  // from a toward b
  // Lever arms across the normal: (r x n)_z = -L_a / |J| for a, +L_b / |J| for b.
  const double rho_a = -inertia[0] * (x[10] - x[8]) / j;
  const double rho_b = inertia[1] * (x[11] - x[9]) / j;
  auto closing = [&](int va, int vb, int wa, int wb) {
    return (x[va] * nx + x[va + 1] * ny + x[wa] * rho_a) -
           (x[vb] * nx + x[vb + 1] * ny + x[wb] * rho_b);
  };
  const double before = closing(0, 2, 8, 9), after = closing(4, 6, 10, 11);
  auto energy = [&](int va, int vb, int wa, int wb) {
    return 0.5 * m[0] * (x[va] * x[va] + x[va + 1] * x[va + 1]) +
           0.5 * m[1] * (x[vb] * x[vb] + x[vb + 1] * x[vb + 1]) + 0.5 * inertia[0] * x[wa] * x[wa] +
           0.5 * inertia[1] * x[wb] * x[wb];
  };
  return {-after / before, energy(0, 2, 8, 9) - energy(4, 6, 10, 11), nx, ny};
}

}  // namespace

std::optional<ContactPointImpact> ContactPointImpactOf(const std::array<double, 8>& velocities,
                                                       const std::array<double, 64>& covariance,
                                                       const std::array<double, 2>& masses,
                                                       const std::array<double, 2>& inertias,
                                                       const std::array<Estimate, 2>& omega_before,
                                                       const std::array<Estimate, 2>& omega_after,
                                                       double z) {
  Eigen::Matrix<double, 12, 1> x;
  for (int k = 0; k < 8; ++k) x[k] = velocities[k];
  x[8] = omega_before[0].value;
  x[9] = omega_before[1].value;
  x[10] = omega_after[0].value;
  x[11] = omega_after[1].value;
  const double j = masses[1] * std::hypot(x[6] - x[2], x[7] - x[3]);
  if (!(j > 1e-9)) return std::nullopt;
  Eigen::Matrix<double, 12, 12> cov = Eigen::Matrix<double, 12, 12>::Zero();
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 8; ++c) cov(r, c) = covariance[r * 8 + c];
  }
  const Estimate* omegas[4] = {&omega_before[0], &omega_before[1], &omega_after[0],
                               &omega_after[1]};
  bool have_sigma = true;
  for (int k = 0; k < 4; ++k) {
    have_sigma = have_sigma && omegas[k]->sigma.has_value();
    cov(8 + k, 8 + k) = omegas[k]->sigma ? *omegas[k]->sigma * *omegas[k]->sigma : 0.0;
  }
  const Eigen::Vector4d q = Quantities(x, masses, inertias);
  Eigen::Matrix<double, 4, 12> jac;
  for (int k = 0; k < 12; ++k) {
    const double h = 1e-7 * std::max(1.0, std::abs(x[k]));
    Eigen::Matrix<double, 12, 1> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    jac.col(k) = (Quantities(xp, masses, inertias) - Quantities(xm, masses, inertias)) / (2 * h);
  }
  const Eigen::Matrix4d cq = jac * cov * jac.transpose();
  auto sigma = [&](int i) {
    return have_sigma ? std::optional<double>(std::sqrt(std::max(0.0, cq(i, i)))) : std::nullopt;
  };
  ContactPointImpact out;
  out.normal = {q[2], q[3]};
  out.restitution = MakeEstimate(q[0], sigma(0), z);
  out.energy_lost_j = MakeEstimate(q[1], sigma(1), z);
  out.omega_before = omega_before;
  out.omega_after = omega_after;
  return out;
}

}  // namespace crashlab::estimation
