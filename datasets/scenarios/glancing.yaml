# Glancing: opposite directions on lines 10 cm apart; the 12 cm wide robots
# overlap by 2 cm and strike corner to corner.
name: glancing
duration_s: 3.0
seed: 3
collision: {restitution: 0.3, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 200
    start: {x_m: -0.5, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 200
    start: {x_m: 0.5, y_m: 0.1, heading_deg: 180, speed_mps: cruise}
