regression: {x: {a: 1}}
assessment: 5
sweep: {track.support.k: [1, 2]}
