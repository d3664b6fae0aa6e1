track: {sleepers: 21
