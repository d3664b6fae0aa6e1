irregularity: {type: german_low, wavelength_max: 0.5 m}
