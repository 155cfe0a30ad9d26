# The two air-table pucks of datasets/real/pucks_collide (Tracker's
# project gives 50 g each; their diameter is about 10 cm in the footage).
vehicles:
  - {name: blue, mass_kg: 0.05, body: puck, diameter_m: 0.1, height_m: 0.02, marker: {color: blue}}
  - {name: red, mass_kg: 0.05, body: puck, diameter_m: 0.1, height_m: 0.02, marker: {color: red}}
