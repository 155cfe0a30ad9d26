# The two carts of datasets/real/two_carts, filmed side on: cart 1
# (with the fan) accelerates on the upper rail, cart 2 rolls at constant speed
# on the lower one. Unmarked: --mode auto follows them by their looks. Tracker's
# project gives each a placeholder mass of 1 kg; the sizes are read off the
# footage (about 17 x 8 cm).
vehicles:
  - {name: cart 1, body: cart, mass_kg: 1.0, length_m: 0.17, width_m: 0.08, height_m: 0.05}
  - {name: cart 2, body: cart, mass_kg: 1.0, length_m: 0.17, width_m: 0.08, height_m: 0.05}
