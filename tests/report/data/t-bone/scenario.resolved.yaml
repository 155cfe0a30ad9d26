# crashlab scenario, every default filled in (docs/scenario.md). Units in the field names.
name: "t-bone"
duration_s: 4.0
seed: 7
physics: {rate_hz: 1000.0}
output: {rate_hz: 100.0}
floor:
  friction: 0.8
  tags: []
collision: {restitution: 0.3, friction: 0.4}
walls:
  restitution: 0.5
  friction: 0.3
  segments: []
lights:
  - {x_m: 1.5, y_m: 0.1, z_m: 0.05, intensity: 1.0}
vehicles:
  - name: "red"
    marker: {color: "red"}
    controller: love
    control_rate_hz: 200.0
    mass_kg: 0.6
    length_m: 0.18
    width_m: 0.12
    height_m: 0.07
    motor: {supply_v: 6.0, resistance_ohm: 8.0, inductance_h: 0.004, back_emf_v_s_per_rad: 0.43, torque_nm_per_a: 0.215, viscous_nm_s_per_rad: 5e-04}
    wheels: {radius_m: 0.0325, track_m: 0.13, axle_x_m: 0.03, inertia_kg_m2: 2e-04, rolling_resistance: 0.015}
    caster: {x_m: -0.07, rolling_resistance: 0.03}
    sensors:
      x_m: 0.085
      y_m: 0.04
      z_m: 0.05
      angle_deg: 30.0
      response_exponent: 2.0
      gain_counts_m2: 92.0
      noise_counts: 2.0
    start: {x_m: -0.8, y_m: 0.0, heading_deg: 0.0, speed_mps: cruise}
  - name: "blue"
    marker: {color: "blue"}
    controller: none
    pwm: 200
    control_rate_hz: 200.0
    mass_kg: 0.6
    length_m: 0.18
    width_m: 0.12
    height_m: 0.07
    motor: {supply_v: 6.0, resistance_ohm: 8.0, inductance_h: 0.004, back_emf_v_s_per_rad: 0.43, torque_nm_per_a: 0.215, viscous_nm_s_per_rad: 5e-04}
    wheels: {radius_m: 0.0325, track_m: 0.13, axle_x_m: 0.03, inertia_kg_m2: 2e-04, rolling_resistance: 0.015}
    caster: {x_m: -0.07, rolling_resistance: 0.03}
    sensors:
      x_m: 0.085
      y_m: 0.04
      z_m: 0.05
      angle_deg: 30.0
      response_exponent: 2.0
      gain_counts_m2: 92.0
      noise_counts: 2.0
    start: {x_m: 0.0, y_m: -0.78, heading_deg: 90.0, speed_mps: cruise}
