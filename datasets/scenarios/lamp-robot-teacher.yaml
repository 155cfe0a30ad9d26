# The teacher's copy of lamp-robot.yaml: the same robot and lamp, with the
# program the footage is rendered with (crashlab render). Change `controller:`
# and render it to stage the footage of another program; give the class
# lamp-robot.yaml, which leaves the program out.
name: lamp-robot
duration_s: 10.0
seed: 7
lights: [{x_m: 0.25, y_m: 0.35, intensity: 1.0}]
vehicles:
  - name: robot
    marker: {color: red}
    controller: love
    start: {x_m: -0.6, y_m: -0.3, heading_deg: 20, speed_mps: cruise}
