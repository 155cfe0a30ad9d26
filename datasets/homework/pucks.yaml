# A real-clip homework: every student gets the same air-puck clip (from
# datasets/real, bundled) and answers from their own marks; the key is
# crashlab's reconstruction of Tracker's hand marks, graded within 3 sigma.
name: pucks
title: "Lab 6: colliding air pucks"
seed: 3
base:
  clip: ../real/pucks_collide/videos/PucksCollide.mp4
  trk: ../real/pucks_collide/PucksCollide.trk
  trk_unit: cm
  vehicles: ../vehicles/pucks.yaml
  tracks: {blue: "blue puck", red: "red puck"}
questions:
  - id: v_blue
    text: "blue's speed before the collision"
    quantity: blue.speed_before
    unit: m/s
    rule: {sigma: 3, rtol: 0.03, partial: [{within: 2, credit: 0.5}]}
  - id: v_red_after
    text: "red's speed after the collision"
    quantity: red.speed_after
    unit: m/s
    rule: {sigma: 3, rtol: 0.03, partial: [{within: 2, credit: 0.5}]}
  - id: p_before
    text: "The total momentum before the collision"
    quantity: momentum_before
    unit: kg m/s
    rule: {sigma: 3, rtol: 0.03}
