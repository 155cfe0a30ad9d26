# A scenario homework staged by speed: the classroom T-bone (blue's motors at
# `pwm: auto`) with each student's own speed for blue. The simulator solves
# the PWM that holds each variant's speed, so blue strikes at the speed the
# student's page gives, and the question is what the impact did.
name: classroom
title: "Lab 7: the classroom T-bone, staged by speed"
seed: 5
base:
  scenario: ../scenarios/classroom.yaml
  footage: none
vary:
  - {field: blue.start.speed_mps, min: 0.31, max: 0.35, step: 0.005}
  - {field: blue.mass_kg, min: 0.5, max: 0.8, step: 0.01}
questions:
  - id: v_blue
    text: "blue's speed just before the impact"
    quantity: blue.speed_before
    unit: m/s
    rule: {rtol: 0.03, sigma: 3, partial: [{within: 2, credit: 0.5}]}
  - id: dv_red
    text: "red's change of velocity in the impact (magnitude)"
    quantity: red.delta_v
    unit: m/s
    rule: {rtol: 0.25, partial: [{within: 2, credit: 0.5}]}
  - id: p_before
    text: "The total momentum just before the impact"
    quantity: momentum_before
    unit: kg m/s
    rule: {rtol: 0.03}
