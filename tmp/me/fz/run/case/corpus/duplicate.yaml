track:
  sleepers: 21
  sleepers: 22
