# Head-on: two robots on one line, motors at constant PWM, unequal masses.
name: head-on
duration_s: 3.0
seed: 1
collision: {restitution: 0.3, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 180
    mass_kg: 0.6
    start: {x_m: -0.5, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 150
    mass_kg: 0.75
    start: {x_m: 0.5, y_m: 0.0, heading_deg: 180, speed_mps: cruise}
