#set track.unsupported.sleepers=[{index: 3, gap: 1 mm}, {index: 5, gap: 2 mm}]
name: explicit voids
track:
  sleepers: 21
