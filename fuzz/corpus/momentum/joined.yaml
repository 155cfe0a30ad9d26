bodies:
  - name: car1
    mass_kg: 1200
    mass_sigma_kg: 10
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, speed_sigma_mps: 0.5, heading_deg: 180, heading_sigma_deg: 2}
    after: {speed_mps: unknown, heading_deg: unknown}
