# The two air pucks of datasets/real/collision_tethered (a Tracker
# bundle): the same green, so crashlab tells them apart by their looks
# (appearance mode). Masses: the project's tracks give "mass A" 1.35 and
# "mass B" (the tethered one) 1.0, in kg by the file (Tracker's default unit,
# whether chosen or not); they are taken as kg here,
# and this file's mass_kg wins over the project's (only their ratio enters
# the relative momentum change and energy lost); the diameter, about 19 cm, is
# read off the footage through the project's calibration tape.
vehicles:
  - {name: mass A, mass_kg: 1.35, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
  - {name: mass B, mass_kg: 1.0, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
