base: .
sweep: {track.support.k: [1]}
