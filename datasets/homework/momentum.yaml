# A momentum homework: every student gets the intersection crash with their
# own masses, speeds and headings (seeded by their id).
name: intersection
title: "Homework 3: the intersection crash"
seed: 2026
base:
  momentum: intersection.yaml
vary:
  - {field: car1.mass_kg, min: 1000, max: 1500, step: 10}
  - {field: car2.mass_kg, min: 700, max: 1000, step: 10}
  - {field: car1.before.speed_mps, min: 6.0, max: 12.0, step: 0.1}
  - {field: car2.before.speed_mps, min: 12.0, max: 20.0, step: 0.1}
  - {field: car2.before.heading_deg, min: 160, max: 200, step: 1}
questions:
  - id: velocity
    text: "The wreck's velocity just after the collision (speed and heading from +x, counter-clockwise)"
    quantity: car2.velocity_after
    unit: m/s
    rule: {rtol: 0.02, heading_atol_deg: 2, partial: [{within: 2.5, credit: 0.5}]}
  - id: heading
    text: "The wreck's heading just after the collision"
    quantity: car2.heading_after
    unit: deg
    rule: {atol: 1.5, partial: [{within: 3, credit: 0.5}]}
  - id: p_total
    text: "The total momentum before the collision (its magnitude)"
    quantity: momentum_before
    unit: kg m/s
    rule: {rtol: 0.02}
  - id: ke1
    text: "car1's kinetic energy before the collision"
    quantity: car1.kinetic_before
    unit: J
    rule: {sigfigs: 3}
  - id: lost
    text: "The kinetic energy lost in the collision"
    quantity: energy_lost
    unit: J
    rule: {rtol: 0.03, partial: [{within: 2, credit: 0.5}]}
