# Crossing in the dark: with no light, map() of a dark reading gives PWM 255,
# so both light lovers drive straight at full speed and meet at the crossing.
name: dark-crossing
duration_s: 3.0
seed: 5
collision: {restitution: 0.3, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: love
    start: {x_m: -0.6, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: love
    start: {x_m: 0.0, y_m: -0.66, heading_deg: 90, speed_mps: cruise}
