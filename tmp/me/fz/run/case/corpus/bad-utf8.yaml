name: x
track:
  sleepers: 21
  spacing: ÿ
