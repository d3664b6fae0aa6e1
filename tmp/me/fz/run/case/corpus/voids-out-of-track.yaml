track:
  sleepers: 11
  unsupported: {count: 3, first: 9}
