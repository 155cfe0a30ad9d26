// The Braitenberg vehicle as a smooth ODE, for the Braitenberg motion model
// (internal to estimation/: used by motion_fit.cc and its tests). Templated so
// that Ceres differentiates it automatically (T = double or a ceres::Jet).
//
// The robot of sim/ without what a position fit cannot see: a unicycle (no
// sideways slip) whose two wheels are driven by the DC motors of
// core::MotorSpec (the electrical lag L/R = 0.5 ms is neglected, the
// mechanical lag of ~45 ms is not), commanded by the controller's mean PWM
// (sim::MeanPwm) from the noise-free light sensors (sim::LightContribution,
// no shadowing by the other vehicle). Rolling resistance acts at the wheels
// and the caster as in the simulator, and each tyre slips forward as its
// small-slip stiffness k (sim::TyreStiffness) needs to pass its traction F:
// quasi-statically, slip = F / k, which the motor's damping B
// (sim::DrivenDamping; b alone while coasting) answers, so that
//   F = s (tau_0 - J a / r) / r,   s = r^2 k / (r^2 k + B),
// tau_0 the shaft torque at no slip and a the contact point's acceleration:
// the wheel passes the share s of its torque and of its inertia.
//
// Equations of motion (Lagrange-d'Alembert with the no-sideways-slip
// constraint at the axle midpoint, which lies d = axle_x_m ahead of the
// centre of mass), with the wheels' shares s_l, s_r and j = J / r^2:
//   [m + (s_l + s_r) j      (s_r - s_l) b j          ] [v']   [Q_v - m d w^2]
//   [(s_r - s_l) b j        I_z + m d^2 + (s_l + s_r) b^2 j] [w'] = [Q_w + m d v w]
//   theta' = w,  centre' = v u - d w u_perp,
// v the axle midpoint's forward speed, w the yaw rate, b half the track, J a
// wheel's inertia, u = (cos theta, sin theta), u_perp = u turned +90 degrees;
// Q_v, Q_w the generalised forces of the shared motor torques and rolling
// resistance. Power balance (equal shares): d/dt (M v.v) / 2 = v Q_v + w Q_w.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "core/units.h"
#include "sim/controller.h"
#include "sim/drivetrain.h"
#include "sim/light_sensor.h"

namespace crashlab::estimation::internal {

// x, y of the centre of mass [m], heading theta [rad], forward speed v of the
// axle midpoint [m/s], yaw rate w [rad/s].
inline constexpr int kRobotStateSize = 5;

class RobotDynamics {
 public:
  // Largest integration step [s]: against the ~45 ms motor lag RK4's error
  // at 5 ms is ~3e-7 of a speed change (tests/estimation/braitenberg_model_test.cc).
  static constexpr double kMaxStepS = 0.005;

  RobotDynamics(const core::VehicleSpec& vehicle, std::vector<core::Light> lights,
                double floor_friction)
      : v_(vehicle), lights_(std::move(lights)), mu_(floor_friction) {
    const double m = v_.mass_kg, r = v_.wheels.radius_m, J = v_.wheels.inertia_kg_m2;
    b_ = 0.5 * v_.wheels.track_m;
    d_ = v_.wheels.axle_x_m;
    caster_arm_ = v_.wheels.axle_x_m - v_.caster.x_m;
    const double i_z = m * (v_.length_m * v_.length_m + v_.width_m * v_.width_m) / 12.0;
    inertia_body_ = i_z + m * d_ * d_;
    wheel_j_ = J / (r * r);
    const sim::NormalLoads loads = sim::StaticLoads(v_);
    wheel_rr_n_ = std::min(v_.wheels.rolling_resistance, mu_) * loads.wheel_n;
    caster_rr_n_ = std::min(v_.caster.rolling_resistance, mu_) * loads.caster_n;
    const double rrk = r * r * sim::TyreStiffness(v_, mu_);
    const double coasting = v_.motor.viscous_nm_s_per_rad, driven = sim::DrivenDamping(v_.motor);
    traction_share_[0] = rrk > 0.0 ? rrk / (rrk + coasting) : 0.0;
    traction_share_[1] = rrk > 0.0 ? rrk / (rrk + driven) : 0.0;
    const double a = core::RadFromDeg(v_.sensors.angle_deg);
    axis_cos_ = std::cos(a);
    axis_sin_ = std::sin(a);
  }

  const core::VehicleSpec& vehicle() const { return v_; }

  // The controller's mean PWM {left, right} at a pose (x, y, theta). With a
  // `program` its parameters are those instead of the vehicle's own (a fit
  // that frees them): kNone {pwm}, kCustom {g00, g01, g10, g11, b0, b1}.
  template <typename T>
  std::array<T, 2> Pwm(const T* pose, const T* program = nullptr) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]), s = sin(pose[2]);
    const core::SensorSpec& ss = v_.sensors;
    T reading[2];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;  // left sensor at +y
      const T p[3] = {pose[0] + ss.x_m * c - sign * ss.y_m * s,
                      pose[1] + ss.x_m * s + sign * ss.y_m * c, T(ss.z_m)};
      const double ca = axis_cos_, sa = sign * axis_sin_;
      const T axis[3] = {ca * c - sa * s, sa * c + ca * s, T(0.0)};
      reading[side] = T(0.0);
      for (const core::Light& light : lights_) {
        reading[side] += sim::LightContribution(ss, p, axis, light);
      }
    }
    if (program != nullptr && v_.controller.kind == core::ControllerKind::kNone) {
      const T pwm = sim::ClampMeanPwm(program[0], 255.0);
      return {pwm, pwm};
    }
    if (program != nullptr && v_.controller.kind == core::ControllerKind::kCustom) {
      return sim::MeanCustomPwm(program, reading[0], reading[1]);
    }
    return sim::MeanPwm(v_.controller, reading[0], reading[1]);
  }

  // Forward speed and yaw rate {v, w} of the robot cruising at the pose: each
  // wheel at its steady speed for its command, its tyre slipping by
  // sim::CruisingSlip, as the simulator starts a robot at `speed_mps:
  // cruise`. The motors' supply voltage is scaled by `supply_scale`.
  template <typename T>
  std::array<T, 2> Cruising(const T* pose, const T& supply_scale,
                            const T* program = nullptr) const {
    const std::array<T, 2> pwm = Pwm(pose, program);
    T ground[2];
    for (int side = 0; side < 2; ++side) {
      const T w = pwm[side] > 0.0 ? sim::SteadyWheelSpeed(v_, Voltage(pwm[side], supply_scale), mu_)
                                  : T(0.0);
      ground[side] = sim::CruisingGroundSpeed(v_, w, mu_);
    }
    return {0.5 * (ground[0] + ground[1]), (ground[1] - ground[0]) / v_.wheels.track_m};
  }

  // d state / dt.
  template <typename T>
  void Derivative(const T* s, const T& supply_scale, T* ds, const T* program = nullptr) const {
    using std::cos;
    using std::sin;
    const double r = v_.wheels.radius_m;
    const core::MotorSpec& m = v_.motor;
    const std::array<T, 2> pwm = Pwm(s, program);
    const T v = s[3], w = s[4];
    T q_v(0.0), q_w(0.0);
    double share[2];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;  // left wheel at -b along the yaw
      const T ground = v + sign * b_ * w;          // the wheel's contact point, forward
      const T wheel = ground / r;                  // at no slip
      T torque = -m.viscous_nm_s_per_rad * wheel;
      const bool driven = pwm[side] > 0.0;  // PWM 0: the bridge is off, no current (coasting)
      if (driven) {
        torque += m.torque_nm_per_a *
                  (Voltage(pwm[side], supply_scale) - m.back_emf_v_s_per_rad * wheel) /
                  m.resistance_ohm;
      }
      share[side] = traction_share_[driven ? 1 : 0];
      const T force = share[side] * torque / r - wheel_rr_n_ * Saturate(ground);
      q_v += force;
      q_w += sign * b_ * force;
    }
    // The caster, caster_arm_ behind the axle, rolls against its own velocity
    // (forward v, sideways -caster_arm w).
    const T lateral = -caster_arm_ * w;
    const T speed = Hypot(v, lateral);
    const T k = caster_rr_n_ /
                (speed < sim::kSlipRegularisationMps ? T(sim::kSlipRegularisationMps) : speed);
    q_v -= k * v;
    q_w -= k * caster_arm_ * caster_arm_ * w;

    const T c = cos(s[2]), sn = sin(s[2]);
    const double md = v_.mass_kg * d_;
    ds[0] = v * c + d_ * w * sn;
    ds[1] = v * sn - d_ * w * c;
    ds[2] = w;
    const double sum = share[0] + share[1], diff = share[1] - share[0];
    const double a11 = v_.mass_kg + sum * wheel_j_, a12 = diff * b_ * wheel_j_;
    const double a22 = inertia_body_ + sum * b_ * b_ * wheel_j_;
    const double det = a11 * a22 - a12 * a12;
    const T f1 = q_v - md * w * w, f2 = q_w + md * v * w;
    ds[3] = (a22 * f1 - a12 * f2) / det;
    ds[4] = (a11 * f2 - a12 * f1) / det;
  }

  // Advances `s` by dt (either sign) in equal RK4 steps of at most kMaxStepS.
  template <typename T>
  void Advance(T* s, const T& supply_scale, double dt, const T* program = nullptr) const {
    if (dt == 0.0) return;
    const int n = static_cast<int>(std::ceil(std::abs(dt) / kMaxStepS - 1e-9));
    const double h = dt / n;
    T k1[kRobotStateSize], k2[kRobotStateSize], k3[kRobotStateSize], k4[kRobotStateSize],
        tmp[kRobotStateSize];
    for (int step = 0; step < n; ++step) {
      Derivative(s, supply_scale, k1, program);
      for (int i = 0; i < kRobotStateSize; ++i) tmp[i] = s[i] + (0.5 * h) * k1[i];
      Derivative(tmp, supply_scale, k2, program);
      for (int i = 0; i < kRobotStateSize; ++i) tmp[i] = s[i] + (0.5 * h) * k2[i];
      Derivative(tmp, supply_scale, k3, program);
      for (int i = 0; i < kRobotStateSize; ++i) tmp[i] = s[i] + h * k3[i];
      Derivative(tmp, supply_scale, k4, program);
      for (int i = 0; i < kRobotStateSize; ++i) {
        s[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      }
    }
  }

  // Velocity of the centre of mass {vx, vy} [m/s].
  template <typename T>
  std::array<T, 2> CentreVelocity(const T* s) const {
    using std::cos;
    using std::sin;
    const T c = cos(s[2]), sn = sin(s[2]);
    return {s[3] * c + d_ * s[4] * sn, s[3] * sn - d_ * s[4] * c};
  }

 private:
  template <typename T>
  T Voltage(const T& pwm, const T& supply_scale) const {
    return supply_scale * (v_.motor.supply_v / 255.0) * pwm;
  }
  // x / max(|x|, regularisation): the simulator's regularised sign.
  template <typename T>
  static T Saturate(const T& x) {
    const double eps = sim::kSlipRegularisationMps;
    return x > eps ? T(1.0) : (x < -eps ? T(-1.0) : x / eps);
  }
  template <typename T>
  static T Hypot(const T& a, const T& b) {
    using std::sqrt;
    const T s = a * a + b * b;
    return s > 0.0 ? sqrt(s) : T(0.0);
  }

  core::VehicleSpec v_;
  std::vector<core::Light> lights_;
  double mu_;
  double b_ = 0.0, d_ = 0.0, caster_arm_ = 0.0;
  double inertia_body_ = 0.0;  // I_z + m d^2 [kg m^2]
  double wheel_j_ = 0.0;       // a wheel's J / r^2 [kg]
  double wheel_rr_n_ = 0.0, caster_rr_n_ = 0.0;
  double traction_share_[2] = {1.0, 1.0};  // coasting, driven
  double axis_cos_ = 1.0, axis_sin_ = 0.0;
};

}  // namespace crashlab::estimation::internal
