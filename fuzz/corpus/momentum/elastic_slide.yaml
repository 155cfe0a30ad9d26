elastic: true
bodies:
  - name: a
    mass_kg: 2
    before: {speed_mps: 3, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: 30}
  - name: b
    mass_kg: 1
    before: {speed_mps: 0}
    after: {slide: {distance_m: 0.5, friction: 0.2, end_speed_mps: 0}, heading_deg: unknown}
