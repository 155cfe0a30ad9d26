# T-bone: red, a light lover, drives east toward a distant lamp; blue, motors
# at a constant PWM 200, drives north into red's right side.
name: t-bone
duration_s: 4.0
seed: 7
physics: {rate_hz: 1000}
floor: {friction: 0.8}
collision: {restitution: 0.3, friction: 0.4}   # between the two vehicles
lights: [{x_m: 1.5, y_m: 0.1, intensity: 1.0}]
vehicles:
  - name: red
    marker: {color: red}
    controller: love
    mass_kg: 0.6
    start: {x_m: -0.8, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: none
    pwm: 200
    start: {x_m: 0.0, y_m: -0.78, heading_deg: 90, speed_mps: cruise}
