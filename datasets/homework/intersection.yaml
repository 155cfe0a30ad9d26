# The base of momentum.yaml: two cars collide at an intersection and stick
# together (docs/momentum.md's example, car1 driving north instead of south).
# homework make varies the given values.
bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: 90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, heading_deg: 180}
    after: {speed_mps: unknown, heading_deg: unknown}
