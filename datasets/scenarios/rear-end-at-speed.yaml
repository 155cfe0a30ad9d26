# Rear-end at speed: red at full PWM from far back runs into blue, which
# crawls ahead on the same line at a quarter of its PWM.
name: rear-end-at-speed
duration_s: 3.0
seed: 5
collision: {restitution: 0.35, friction: 0.4}
vehicles:
  - name: red
    marker: {color: red}
    controller: none
    pwm: 255
    start: {x_m: -1.0, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 60
    start: {x_m: -0.3, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
