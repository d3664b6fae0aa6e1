track:
  unsupported:
    sleepers: [{index: 4, gap: 1 mm}, {index: 4, gap: 2 mm}, {index: 200, gap: 1 mm}]
