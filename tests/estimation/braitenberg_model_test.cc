// The Braitenberg motion model: its dynamics against closed forms and the
// power balance, and its fit against the simulator it models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "estimation/braitenberg_dynamics.h"
#include "estimation/motion_fit.h"
#include "sim/drivetrain.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

using internal::RobotDynamics;

core::VehicleSpec ConstantPwm(int pwm) {
  core::VehicleSpec v;
  v.name = "robot";
  v.controller.kind = core::ControllerKind::kNone;
  v.controller.pwm = pwm;
  return v;
}

// Driving straight at a constant PWM the model is linear: the speed relaxes
// exponentially to the cruising speed with the motor's mechanical time
// constant tau = (m r^2 / 2 + s J) / (s B), B = k_t k_e / R + b the motor's
// damping and s = r^2 k / (r^2 k + B) the share of torque and wheel inertia
// the slipping tyre (stiffness k) passes on. The cruising speed is the rim's
// less the slip.
TEST(BraitenbergDynamics, SpeedRelaxesToTheCruisingSpeedWithTheMotorTimeConstant) {
  const core::VehicleSpec v = ConstantPwm(200);
  const RobotDynamics robot(v, {}, 0.8);
  const double r = v.wheels.radius_m;
  const core::MotorSpec& m = v.motor;
  const double damping =
      m.torque_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm + m.viscous_nm_s_per_rad;
  const double rrk = r * r * sim::TyreStiffness(v, 0.8);
  const double share = rrk / (rrk + damping);
  const double tau = (0.5 * v.mass_kg * r * r + share * v.wheels.inertia_kg_m2) / (share * damping);
  const double slip = sim::CruisingSlip(v, 0.8);
  const double cruise = r * sim::SteadyWheelSpeed(v, m.supply_v * 200 / 255.0, 0.8) - slip;
  const double v0 = 0.1;
  double s[5] = {0.0, 0.0, 0.0, v0, 0.0};
  double t = 0.0;
  for (double k : {0.5, 1.0, 2.0, 4.0}) {
    robot.Advance(s, 1.0, k * tau - t);
    t = k * tau;
    // RK4 at 5 ms steps, h / tau = 0.12: its error is ~3e-7 of the speed change.
    EXPECT_NEAR(s[3], cruise + (v0 - cruise) * std::exp(-k), 1e-6 * (cruise - v0))
        << "at t = " << k << " tau";
  }
  std::printf("motor time constant %.2f ms, cruising speed %.5f m/s (tyre slip %.3f mm/s)\n",
              1e3 * tau, cruise, 1e3 * slip);
  EXPECT_GT(slip, 0.0);
  EXPECT_NEAR(s[1], 0.0, 1e-15);
  EXPECT_NEAR(s[4], 0.0, 1e-15);
  // The cruising state the fit starts from is that speed, and a fixed point.
  EXPECT_NEAR(robot.Cruising(s, 1.0)[0], cruise, 1e-12);
}

// The same step response from the simulator itself (Bullet, the tyres'
// slip dynamics, the 0.5 ms electrical lag the model leaves out): a robot
// launched at 0.1 m/s at PWM 200 reaches its cruise as the model says,
// within 2 % of the speed change. Measured: 1.4 % at the simulator's 1 kHz,
// 0.7 % at 4 and 10 kHz; the simulator's step is coarse against the 1.2 ms
// mode of wheel and tyre, and at 1 kHz its robot accelerates as if its tyres
// did not slip (lag 42.9 ms, where the continuous equations give 44.1-44.7).
TEST(BraitenbergDynamics, StepResponseMatchesTheSimulator) {
  core::Scenario sc;
  sc.name = "step";
  sc.duration_s = 0.3;
  sc.seed = 1;
  sc.floor_friction = 0.8;
  sc.output_rate_hz = sc.physics_rate_hz;
  core::VehicleSpec v = ConstantPwm(200);
  v.start = {0.0, 0.0, 0.0, 0.1};
  sc.vehicles.push_back(v);
  const sim::SimResult r = sim::Simulate(sc);
  const RobotDynamics robot(v, {}, sc.floor_friction);
  double s[5] = {0.0, 0.0, 0.0, 0.1, 0.0};
  double t = 0.0, worst = 0.0;
  const double cruise = robot.Cruising(s, 1.0)[0];
  for (const auto& row : r.trajectory) {
    if (row.t_s < 0.01 || std::abs(row.t_s * 100 - std::lround(row.t_s * 100)) > 1e-6) continue;
    robot.Advance(s, 1.0, row.t_s - t);
    t = row.t_s;
    worst = std::max(worst, std::abs(std::hypot(row.vx_mps, row.vy_mps) - s[3]));
  }
  std::printf(
      "step 0.1 -> %.4f m/s: the model within %.2e m/s of the simulator (%.2f %% of the "
      "change)\n",
      cruise, worst, 100 * worst / (cruise - 0.1));
  EXPECT_LT(worst, 0.02 * (cruise - 0.1));
}

// Coasting (PWM 0) without rolling resistance only the gearboxes' viscous
// friction b takes energy, through tyres that pass s = r^2 k / (r^2 k + b) of
// it: d/dt (M_v v^2 + M_w w^2) / 2 = -s (b / r^2) sum of the wheels' ground
// speeds squared. The centre of mass off the axle couples v and w (m d w^2,
// m d v w); those terms exchange energy without making or losing any, so a
// sign error in them would break this balance.
TEST(BraitenbergDynamics, CoastingLosesExactlyTheViscousWork) {
  core::VehicleSpec v = ConstantPwm(0);
  v.wheels.rolling_resistance = 0.0;
  v.caster.rolling_resistance = 0.0;
  const RobotDynamics robot(v, {}, 0.8);
  const double m = v.mass_kg, r = v.wheels.radius_m, J = v.wheels.inertia_kg_m2;
  const double rrk = r * r * sim::TyreStiffness(v, 0.8);
  const double share = rrk / (rrk + v.motor.viscous_nm_s_per_rad);
  const double b = 0.5 * v.wheels.track_m, d = v.wheels.axle_x_m;
  const double i_z = m * (v.length_m * v.length_m + v.width_m * v.width_m) / 12.0;
  const double mass_v = m + 2.0 * share * J / (r * r);
  const double mass_w = i_z + m * d * d + 2.0 * share * J * b * b / (r * r);
  auto energy = [&](const double* s) {
    return 0.5 * mass_v * s[3] * s[3] + 0.5 * mass_w * s[4] * s[4];
  };
  auto dissipation = [&](const double* s) {
    const double wl = (s[3] - b * s[4]) / r, wr = (s[3] + b * s[4]) / r;
    return share * v.motor.viscous_nm_s_per_rad * (wl * wl + wr * wr);
  };
  double s[5] = {0.0, 0.0, 0.0, 0.3, 2.0};  // moving and turning
  const double e0 = energy(s);
  double lost = 0.0;
  const double h = 1e-4;
  for (int k = 0; k < 5000; ++k) {  // 0.5 s, trapezoidal work
    const double p0 = dissipation(s);
    robot.Advance(s, 1.0, h);
    lost += 0.5 * h * (p0 + dissipation(s));
  }
  std::printf("coasting 0.5 s: energy %.6f -> %.6f mJ, viscous work %.6f mJ\n", 1e3 * e0,
              1e3 * energy(s), 1e3 * lost);
  EXPECT_GT(lost, 0.01 * e0);  // the test sees a real loss
  EXPECT_NEAR(e0 - energy(s), lost, 1e-6 * e0);
}

// One vehicle's simulated track at `fps` from t = 0 to `t_to`, with noise.
std::vector<TrackPoint> Observe(const sim::SimResult& truth, std::size_t vehicles,
                                std::size_t index, double fps, double t_to, double noise,
                                core::Rng* rng) {
  std::vector<TrackPoint> out;
  const double rate = 1.0 / (truth.trajectory[vehicles].t_s - truth.trajectory[0].t_s);
  const long every = std::lround(rate / fps);
  for (std::size_t row = 0; row < truth.trajectory.size(); row += vehicles * every) {
    const auto& s = truth.trajectory[row + index];
    if (s.t_s > t_to + 1e-9) break;
    TrackPoint p;
    p.t_s = s.t_s;
    p.x_m = s.x_m + (rng ? noise * rng->Normal() : 0.0);
    p.y_m = s.y_m + (rng ? noise * rng->Normal() : 0.0);
    out.push_back(p);
  }
  return out;
}

struct LoveLamp {
  core::Scenario sc = core::LoadScenario("datasets/scenarios/love-lamp.yaml");
  sim::SimResult truth;
  LoveLamp() {
    core::Scenario fine = sc;
    fine.output_rate_hz = fine.physics_rate_hz;
    truth = sim::Simulate(fine);
  }
  BraitenbergRobot Robot(std::size_t v) const {
    return {sc.vehicles[v], sc.lights, sc.floor_friction};
  }
};

// The love robots turn toward the lamp from the start: a straight line misses
// their curve by 0.08 mm rms over the first half second, the robot itself by
// less than a tenth of that. The selection sees it.
TEST(BraitenbergModel, FitsTheSimulatedLoveRobotAndIsSelected) {
  const LoveLamp lamp;
  for (std::size_t v = 0; v < lamp.sc.vehicles.size(); ++v) {
    const BraitenbergRobot robot = lamp.Robot(v);
    const auto track = Observe(lamp.truth, lamp.sc.vehicles.size(), v, 30, 0.5, 0, nullptr);
    MotionFitOptions options;
    options.noise_sigma_m = 0.0001;  // rendered footage's ArUco tracks: 0.05-0.12 mm
    const MotionFitResult r = FitMotion(track, "love-lamp", options, &robot);
    ASSERT_TRUE(r.braitenberg.fitted) << r.braitenberg.not_fitted_reason;
    const auto& s0 = lamp.truth.trajectory[v];
    const MotionState st = StateAt(r.braitenberg, 0.0, options);
    const double speed = std::hypot(s0.vx_mps, s0.vy_mps);
    const double speed_err = (st.speed_mps.value - speed) / speed;
    const double heading_err = (st.heading_rad.value - s0.heading_rad) * 180 / M_PI;
    std::printf(
        "%s: rms residual %.4f mm (constant velocity %.4f mm, constant acceleration %.4f mm); "
        "speed %.2f %% off, heading %.3f deg off, supply scale %.4f\n  %s\n",
        robot.vehicle.name.c_str(), 1e3 * r.braitenberg.rms_residual_m,
        1e3 * r.constant_velocity.rms_residual_m, 1e3 * r.constant_acceleration.rms_residual_m,
        100 * speed_err, heading_err, r.braitenberg.state[3], r.selection_reason.c_str());
    EXPECT_EQ(r.selected, MotionModel::kBraitenberg);
    EXPECT_LT(r.braitenberg.rms_residual_m, 0.2 * r.constant_velocity.rms_residual_m);
    // The smooth model's limits: the robot's PWM is an integer, up to half a
    // count (0.25 % of the speed) from the mean the model uses at any
    // instant; over the window it averages out (measured: speed 0.02-0.04 %,
    // heading 0.000-0.010 deg, supply scale 1.0000-1.0006).
    EXPECT_LT(std::abs(speed_err), 0.001);
    EXPECT_LT(std::abs(heading_err), 0.05);
    EXPECT_NEAR(r.braitenberg.state[3], 1.0, 0.002);
  }
}

// Monte Carlo at the noise (30 fps, 2 mm): the Braitenberg model's
// initial speed and heading errors against its own sigmas, beside constant
// velocity's on the same tracks.
TEST(BraitenbergModel, ErrorBarsAreHonestOnACurvingRobot) {
  const LoveLamp lamp;
  const std::size_t v = 0;
  const BraitenbergRobot robot = lamp.Robot(v);
  const auto& s0 = lamp.truth.trajectory[v];
  const double speed = std::hypot(s0.vx_mps, s0.vy_mps);
  const int trials = 100;
  struct Tally {
    double se2 = 0, he2 = 0, ss2 = 0, hs2 = 0;
    int covered = 0;
  };
  Tally tally[2];
  for (int trial = 0; trial < trials; ++trial) {
    core::Rng rng(31, core::RandomStream::kMonteCarlo, static_cast<std::uint64_t>(trial));
    const auto track = Observe(lamp.truth, lamp.sc.vehicles.size(), v, 30, 0.5, 0.002, &rng);
    MotionFitOptions options;
    options.noise_sigma_m = 0.002;
    const MotionFitResult r = FitMotion(track, "love-lamp", options, &robot);
    const MotionFit* fits[2] = {&r.braitenberg, &r.constant_velocity};
    for (int k = 0; k < 2; ++k) {
      const MotionState st = StateAt(*fits[k], 0.0, options);
      const double se = st.speed_mps.value - speed;
      const double he = std::remainder(st.heading_rad.value - s0.heading_rad, 2 * M_PI);
      tally[k].se2 += se * se;
      tally[k].he2 += he * he;
      tally[k].ss2 += std::pow(*st.speed_mps.sigma, 2);
      tally[k].hs2 += std::pow(*st.heading_rad.sigma, 2);
      tally[k].covered += st.speed_mps.lower <= speed && speed <= st.speed_mps.upper;
    }
  }
  const char* names[2] = {"braitenberg", "constant velocity"};
  double ratio[2][2];
  for (int k = 0; k < 2; ++k) {
    ratio[k][0] = std::sqrt(tally[k].se2 / tally[k].ss2);
    ratio[k][1] = std::sqrt(tally[k].he2 / tally[k].hs2);
    std::printf(
        "%s, %d tracks: speed RMSE %.5f m/s over rms sigma %.5f (ratio %.2f), heading RMSE "
        "%.3f deg over %.3f (ratio %.2f); 95 %% speed intervals cover the truth %d times\n",
        names[k], trials, std::sqrt(tally[k].se2 / trials), std::sqrt(tally[k].ss2 / trials),
        ratio[k][0], std::sqrt(tally[k].he2 / trials) * 180 / M_PI,
        std::sqrt(tally[k].hs2 / trials) * 180 / M_PI, ratio[k][1], tally[k].covered);
  }
  // 100 trials: a ratio's own scatter is ~7 %.
  EXPECT_LT(std::abs(ratio[0][0] - 1.0), 0.2);
  EXPECT_LT(std::abs(ratio[0][1] - 1.0), 0.2);
  EXPECT_GE(tally[0].covered, 88);
}

}  // namespace
}  // namespace crashlab::estimation
