# The two air pucks of datasets/real/collision_elastic_inelastic (a Tracker
# bundle): the same green, so crashlab follows them by their looks. One puck
# ("mass A", entering from the left) is cut by the picture's edge in the
# first frame: each is started where it is first whole, and the project's
# hand marks of the tracks of these names say which is which. The project
# gives both 1.0 with no unit, and says that one is 35 % more massive than
# the other without saying which: the tracks conserve momentum with mass A
# the heavier (1.35 and 1.0 kg here, as for the tethered clip of the same
# library); `crashlab reconstruct` reports what the tracks say of the mass
# ratio. The diameter, about 19 cm, is read off the footage through the
# calibration tape.
vehicles:
  - {name: mass A, mass_kg: 1.35, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
  - {name: mass B, mass_kg: 1.0, body: puck, diameter_m: 0.19, height_m: 0.03, marker: {color: green}}
