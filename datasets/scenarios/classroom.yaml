# The classroom crash of docs/classroom.md: the T-bone filmed from a phone held
# at an angle, four printed floor tags beside the robots' paths so that the
# camera calibrates from the footage itself. Red, a light lover, drives east
# toward a lamp; blue drives north into its side at about 0.33 m/s (pwm: auto
# solves the PWM for that speed).
name: classroom
duration_s: 4.0
seed: 11
floor:
  friction: 0.8
  tags:
    - {id: 20, x_m: -0.55, y_m: 0.45, side_m: 0.15}
    - {id: 21, x_m: 0.55, y_m: 0.45, side_m: 0.15}
    - {id: 22, x_m: -0.55, y_m: -0.5, side_m: 0.15}
    - {id: 23, x_m: 0.55, y_m: -0.5, side_m: 0.15}
collision: {restitution: 0.3, friction: 0.4}
lights: [{x_m: 1.5, y_m: 0.1, intensity: 1.0}]
camera: {tilt_deg: 30, look_at: {x_m: 0.0, y_m: -0.12}, height_m: 1.9}
vehicles:
  - name: red
    marker: {aruco_id: 3}
    controller: love
    start: {x_m: -0.8, y_m: 0.0, heading_deg: 0, speed_mps: cruise}
  - name: blue
    marker: {aruco_id: 7}
    controller: none
    pwm: auto
    start: {x_m: 0.0, y_m: -0.78, heading_deg: 90, speed_mps: 0.33}
