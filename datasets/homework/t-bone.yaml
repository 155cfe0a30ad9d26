# A scenario homework: the bundled T-bone with each student's masses, speed of
# the striking robot and restitution; the pack holds the simulated trajectory
# (footage: render to render each student's footage too, slowly).
name: t-bone
title: "Lab 5: reconstruct the T-bone"
seed: 11
base:
  scenario: ../scenarios/t-bone.yaml
  footage: none
vary:
  - {field: red.mass_kg, min: 0.5, max: 0.8, step: 0.01}
  - {field: blue.mass_kg, min: 0.5, max: 0.8, step: 0.01}
  - {field: collision.restitution, min: 0.2, max: 0.5, step: 0.01}
questions:
  - id: v_red
    text: "red's speed just before the impact"
    quantity: red.speed_before
    unit: m/s
    rule: {rtol: 0.03, sigma: 3, partial: [{within: 2, credit: 0.5}]}
  - id: dv_blue
    text: "blue's change of velocity in the impact (magnitude)"
    quantity: blue.delta_v
    unit: m/s
    rule: {rtol: 0.25, partial: [{within: 2, credit: 0.5}]}
  - id: p_before
    text: "The total momentum just before the impact"
    quantity: momentum_before
    unit: kg m/s
    rule: {rtol: 0.03}
  - id: program
    text: "Which Braitenberg program does red run (love, fear, aggression, explorer)?"
    quantity: red.controller
    rule: {rtol: 0}
