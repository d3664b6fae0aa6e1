irregularity: {type: german_low, wavelength_min: 60 m, wavelength_max: 50 m, components: 10, seed: 7}
