# Parked target: red at full PWM drives into the side of blue, parked with
# its motors off across red's path.
name: parked-target
duration_s: 3.0
seed: 6
collision: {restitution: 0.3, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 255
    start: {x_m: -0.8, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 0
    start: {x_m: 0.0, y_m: 0.02, heading_deg: 90, speed_mps: 0}
