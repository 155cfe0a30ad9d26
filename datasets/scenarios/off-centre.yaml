# Off-centre T-bone: blue drives into red's side 6 cm behind red's centre,
# so red is spun as well as pushed.
name: off-centre
duration_s: 3.0
seed: 4
collision: {restitution: 0.4, friction: 0.3}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 170
    start: {x_m: -0.7, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 200
    start: {x_m: -0.06, y_m: -0.6, heading_deg: 90, speed_mps: cruise}
