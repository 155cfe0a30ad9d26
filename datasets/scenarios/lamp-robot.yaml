# One robot and one lamp, filmed for 10 s: what program is it running?
# (crashlab identify; the exercise of the paper this project started from).
# The class's copy: the robot's program is left out, since it is the question
# (identify fits every hypothesis under these lamps, floor and hardware).
# Simulated or rendered as it is, the robot would run the default program
# (docs/scenario.md); the footage is rendered from the teacher's copy,
# lamp-robot-teacher.yaml, which names it.
name: lamp-robot
duration_s: 10.0
seed: 7
lights: [{x_m: 0.25, y_m: 0.35, intensity: 1.0}]
vehicles:
  - name: robot
    marker: {color: red}
    start: {x_m: -0.6, y_m: -0.3, heading_deg: 20, speed_mps: cruise}
