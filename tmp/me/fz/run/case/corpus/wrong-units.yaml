track:
  support: {k: 50 MN}
  rail: {I: 3e-5 m^(5/2)}
