sweep: {track.support.k: [1, 2]}
regression: 5
