// Residuals of the motion-model fits (internal to estimation/: used by
// motion_fit.cc and by the tests that check their Jacobians). Plain templated
// functors, written for ceres::AutoDiffCostFunction but with no Ceres include.
//
// Each residual is one observed position minus the model's position at the
// observation's time, divided by the observation's 1-sigma: whitened, 2 values
// (x, y). tau_s is the observation time minus the fit's reference time.
#pragma once

namespace crashlab::estimation::internal {

// Constant velocity: p(tau) = p0 + v tau.
// Parameter blocks: p0 [m] (2), v [m/s] (2).
struct ConstantVelocityResidual {
  double tau_s;
  double x_m;
  double y_m;
  double inv_sigma_per_m;

  template <typename T>
  bool operator()(const T* p0, const T* v, T* residual) const {
    residual[0] = (p0[0] + v[0] * tau_s - x_m) * inv_sigma_per_m;
    residual[1] = (p0[1] + v[1] * tau_s - y_m) * inv_sigma_per_m;
    return true;
  }
};

// Constant acceleration: p(tau) = p0 + v0 tau + a tau^2 / 2.
// Parameter blocks: p0 [m] (2), v0 [m/s] (2), a [m/s^2] (2).
struct ConstantAccelerationResidual {
  double tau_s;
  double x_m;
  double y_m;
  double inv_sigma_per_m;

  template <typename T>
  bool operator()(const T* p0, const T* v0, const T* a, T* residual) const {
    const double half_tau2 = 0.5 * tau_s * tau_s;
    residual[0] = (p0[0] + v0[0] * tau_s + a[0] * half_tau2 - x_m) * inv_sigma_per_m;
    residual[1] = (p0[1] + v0[1] * tau_s + a[1] * half_tau2 - y_m) * inv_sigma_per_m;
    return true;
  }
};

}  // namespace crashlab::estimation::internal
