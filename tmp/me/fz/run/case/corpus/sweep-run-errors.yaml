sweep:
  track.unsupported.sleepers.0.gap: [1 mm]
  vehicle.model: [ten_dof, bogus]
