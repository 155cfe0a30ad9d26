# Rear-end: red at full PWM catches blue, which crawls ahead on the same line.
name: rear-end
duration_s: 3.0
seed: 2
collision: {restitution: 0.3, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 255
    start: {x_m: -0.6, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 90
    start: {x_m: -0.1, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
