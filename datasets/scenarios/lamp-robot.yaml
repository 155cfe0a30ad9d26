# One robot and one lamp, filmed for 10 s: what program is it running?
# (crashlab identify; the exercise of the paper this project started from).
# Change `controller:` and render it to stage the footage of another program.
name: lamp-robot
duration_s: 10.0
seed: 7
lights: [{x_m: 0.25, y_m: 0.35, intensity: 1.0}]
vehicles:
  - name: robot
    marker: {color: red}
    controller: love
    start: {x_m: -0.6, y_m: -0.3, heading_deg: 20, speed_mps: cruise}
