#include "sim/drivetrain.h"

#include <algorithm>
#include <cmath>

namespace crashlab::sim {

double StepMotor(const core::MotorSpec& m, int pwm, double wheel_speed_radps, double dt_s,
                 MotorState* state) {
  double target_a = 0.0;
  if (pwm > 0) {
    const double voltage = m.supply_v * static_cast<double>(pwm) / 255.0;
    target_a = (voltage - m.back_emf_v_s_per_rad * wheel_speed_radps) / m.resistance_ohm;
  }
  if (state->decay_dt_s != dt_s) {
    state->decay = std::exp(-dt_s * m.resistance_ohm / m.inductance_h);
    state->decay_dt_s = dt_s;
  }
  state->current_a = target_a + (state->current_a - target_a) * state->decay;
  return m.torque_nm_per_a * state->current_a - m.viscous_nm_s_per_rad * wheel_speed_radps;
}

double NoLoadWheelSpeed(const core::MotorSpec& m, int pwm) {
  if (pwm <= 0) return 0.0;
  const double voltage = m.supply_v * static_cast<double>(pwm) / 255.0;
  // k_t i = b w  and  i = (V - k_e w) / R
  return m.torque_nm_per_a * voltage /
         (m.torque_nm_per_a * m.back_emf_v_s_per_rad + m.viscous_nm_s_per_rad * m.resistance_ohm);
}

NormalLoads StaticLoads(const core::VehicleSpec& v) {
  const double weight = v.mass_kg * kGravityMps2;
  const double xa = v.wheels.axle_x_m, xc = v.caster.x_m;
  const double axle_load = weight * xc / (xc - xa);
  return {0.5 * axle_load, weight - axle_load};
}

double RollingResistancePerWheel(const core::VehicleSpec& v, double floor_friction) {
  const NormalLoads loads = StaticLoads(v);
  return std::min(v.wheels.rolling_resistance, floor_friction) * loads.wheel_n +
         std::min(v.caster.rolling_resistance, floor_friction) * 0.5 * loads.caster_n;
}

double FrictionStiffness(double mu_times_normal_n, double slip_speed_mps) {
  return mu_times_normal_n / std::max(std::abs(slip_speed_mps), kSlipRegularisationMps);
}

double TyreStiffness(const core::VehicleSpec& v, double floor_friction) {
  return std::max(floor_friction, 0.0) * StaticLoads(v).wheel_n / kSlipRegularisationMps;
}

double CruisingSlip(const core::VehicleSpec& v, double floor_friction) {
  const double k = TyreStiffness(v, floor_friction);
  // Beyond kSlipRegularisationMps the tyre pulls at most mu N whatever it
  // slips (a floor too slippery for the rolling resistance: no cruise).
  return k > 0.0
             ? std::min(RollingResistancePerWheel(v, floor_friction) / k, kSlipRegularisationMps)
             : 0.0;
}

double DitheredWheelSpeed(const core::VehicleSpec& v, const std::array<double, 256>& share,
                          double floor_friction) {
  // The voltage and the bridge's on-time averaged over the shares (PWM 0:
  // off, no voltage).
  double volts = 0.0, on = 0.0;
  for (int p = 1; p < 256; ++p) {
    volts += share[p] * v.motor.supply_v * p / 255.0;
    on += share[p];
  }
  return SteadyWheelSpeed(v, volts, floor_friction, on);
}

}  // namespace crashlab::sim
