name: |
  block
track:
  support:
    k: >-
      50 MN/m
  sleepers: !!int "21"
  spacing: !!str 0.6 m
vehicle: {model: "moving_loads", axles: ['0', "2.5 m"], axle_load: ~}
