# The two air pucks of datasets/real/collision_elastic_inelastic (a Tracker
# bundle): the same green, so crashlab follows them by their looks. One puck
# is cut by the picture's edge in the first frame: each is started where it
# is first whole. The project gives both "mass A" and "mass B" 1.0 with no
# unit, and says that one is 35 % more massive than the other without saying
# which: 1.0 and 1.35 kg here as for the tethered clip of the same library;
# `crashlab reconstruct` reports what the tracks say of the mass ratio. The
# diameter, about 19 cm, is read off the footage through the calibration tape.
vehicles:
  - {name: mass A, mass_kg: 1.0, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
  - {name: mass B, mass_kg: 1.35, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
