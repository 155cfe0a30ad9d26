// The parts of one drive side: DC motor, wheel, and the tyre on the floor.
// Pure functions on plain state so each can be tested against closed forms.
#pragma once

#include <array>

#include "core/scenario.h"

namespace crashlab::sim {

struct MotorState {
  double current_a = 0.0;
  // exp(-dt R / L) for the last dt seen: the step is fixed, so it is computed once.
  double decay_dt_s = -1.0;
  double decay = 0.0;
};

// Advances the armature current over dt with the wheel speed held fixed and
// returns the torque on the wheel shaft [N m] (motor torque less gearbox viscous
// friction). The averaged H-bridge model: PWM p > 0 applies p/255 of the supply
// voltage; PWM 0 disables the bridge (coasting), so no current flows and the
// back-EMF brakes nothing. The electrical lag L/R is integrated exactly
// (exponential), so any dt is stable.
double StepMotor(const core::MotorSpec& motor, int pwm, double wheel_speed_radps, double dt_s,
                 MotorState* state);

// Steady-state wheel speed of an unloaded motor at a PWM [rad/s].
double NoLoadWheelSpeed(const core::MotorSpec& motor, int pwm);

inline constexpr double kGravityMps2 = 9.81;

// Static normal loads from the moment balance about the centre of mass [N].
struct NormalLoads {
  double wheel_n = 0.0;  // each drive wheel
  double caster_n = 0.0;
};
NormalLoads StaticLoads(const core::VehicleSpec& vehicle);

// Rolling resistance force of one drive wheel while it rolls: its own and
// half the caster's (none on a frictionless floor) [N].
double RollingResistancePerWheel(const core::VehicleSpec& vehicle, double floor_friction);

// How the wheel's shaft torque falls with its speed while the bridge is on,
// -d torque / d wheel speed = k_t k_e / R + b [N m s/rad] (with it off, b).
inline double DrivenDamping(const core::MotorSpec& m) {
  return m.torque_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm + m.viscous_nm_s_per_rad;
}

// Steady-state wheel speed of a vehicle driving straight with `voltage` on
// its motor (> 0; PWM p applies supply_v p / 255): motor torque balances
// rolling resistance [rad/s], never negative (the chassis runs CruisingSlip
// slower than the wheel's rim). With the bridge on for only `on_fraction` of
// the time, `voltage` is the mean over all of it:
//   k_t (V - on k_e w) / R - b w = r RR.
// A template for the Braitenberg motion model's derivatives (T = double or a
// ceres::Jet).
template <typename T>
T SteadyWheelSpeed(const core::VehicleSpec& v, const T& voltage, double floor_friction,
                   double on_fraction = 1.0) {
  const core::MotorSpec& m = v.motor;
  const T w = (m.torque_nm_per_a * voltage / m.resistance_ohm -
               v.wheels.radius_m * RollingResistancePerWheel(v, floor_friction)) /
              (on_fraction * m.torque_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm +
               m.viscous_nm_s_per_rad);
  return w < 0.0 ? T(0.0) : w;
}

// The steady wheel speed under a PWM that changes fast against the motor's
// lag: `share[p]` is the fraction of the time at PWM p (summing to 1); the
// mean shaft torque balances the rolling resistance [rad/s], never negative.
// SteadyWheelSpeed at supply_v p / 255 when one PWM p > 0 has it all.
double DitheredWheelSpeed(const core::VehicleSpec& vehicle, const std::array<double, 256>& share,
                          double floor_friction);

// Regularised Coulomb friction of a tyre (or caster) contact: force opposing
// the slip velocity, magnitude mu * N once the slip exceeds kSlipRegularisation,
// rising linearly below it (a stiff linear tyre at small slip, which also keeps
// the explicit coupling to the rigid body stable). Returns the secant
// stiffness k [N s/m] such that force = -k * slip for the slip given.
inline constexpr double kSlipRegularisationMps = 0.01;
double FrictionStiffness(double mu_times_normal_n, double slip_speed_mps);

// A drive wheel's tyre at small slip, at its static load: traction k (r w - v)
// [N s/m], k = mu N / kSlipRegularisationMps; 0 on a frictionless floor.
double TyreStiffness(const core::VehicleSpec& vehicle, double floor_friction);

// The forward slip r w - v [m/s] of a driven wheel in steady straight running:
// its tyre pulls the rolling resistance (RollingResistancePerWheel), so the
// chassis runs this much slower than the rim (~0.35 mm/s for the bundled
// robot, whatever its speed; 0 on a frictionless floor, which has no rolling
// resistance).
double CruisingSlip(const core::VehicleSpec& vehicle, double floor_friction);

// The forward speed of a driven wheel's contact point cruising with its rim
// at r w: the rim's less CruisingSlip, 0 for a wheel that does not turn,
// never negative [m/s]. A template for the Braitenberg motion model.
template <typename T>
T CruisingGroundSpeed(const core::VehicleSpec& v, const T& wheel_radps, double floor_friction) {
  if (!(wheel_radps > 0.0)) return T(0.0);
  const T ground = v.wheels.radius_m * wheel_radps - CruisingSlip(v, floor_friction);
  return ground < 0.0 ? T(0.0) : ground;
}

}  // namespace crashlab::sim
