# Two light lovers (Braitenberg 3a) converge on one lamp and meet in front of it.
name: love-lamp
duration_s: 6.0
seed: 4
collision: {restitution: 0.3, friction: 0.4}
lights: [{x_m: 0.0, y_m: 0.8, intensity: 0.3}]
vehicles:
  - name: red
    marker: {color: red}
    controller: love
    start: {x_m: -0.5, y_m: -0.1, heading_deg: 60, speed_mps: cruise}
  - name: blue
    marker: {color: blue}
    controller: love
    start: {x_m: 0.5, y_m: -0.1, heading_deg: 120, speed_mps: cruise}
