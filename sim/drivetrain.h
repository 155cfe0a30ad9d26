// The parts of one drive side: DC motor, wheel, and the tyre on the floor.
// Pure functions on plain state so each can be tested against closed forms.
#pragma once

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

// Steady-state wheel speed of a vehicle driving straight at a PWM on a floor
// of the given friction: motor torque balances rolling resistance (the wheels'
// and half the caster's per wheel; none on a frictionless floor) [rad/s].
// The tyre slip this load needs (~0.1 % of the speed) is neglected.
double CruisingWheelSpeed(const core::VehicleSpec& vehicle, int pwm, double floor_friction);

// Regularised Coulomb friction of a tyre (or caster) contact: force opposing
// the slip velocity, magnitude mu * N once the slip exceeds kSlipRegularisation,
// rising linearly below it (a stiff linear tyre at small slip, which also keeps
// the explicit coupling to the rigid body stable). Returns the secant
// stiffness k [N s/m] such that force = -k * slip for the slip given.
inline constexpr double kSlipRegularisationMps = 0.01;
double FrictionStiffness(double mu_times_normal_n, double slip_speed_mps);

}  // namespace crashlab::sim
