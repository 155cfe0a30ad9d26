# The two air pucks of datasets/real/collision_tethered (a Tracker
# bundle): the same green, so crashlab tells them apart by their looks
# (appearance mode). Masses as the project's tracks give them ("mass A"
# 1.35 kg, "mass B" 1.0 kg, the tethered one); the diameter, about 19 cm, is
# read off the footage through the project's calibration tape.
vehicles:
  - {name: mass A, mass_kg: 1.35, length_m: 0.19, width_m: 0.19, height_m: 0.03, marker: {color: green}}
  - {name: mass B, mass_kg: 1.0, length_m: 0.19, width_m: 0.19, height_m: 0.03, marker: {color: green}}
