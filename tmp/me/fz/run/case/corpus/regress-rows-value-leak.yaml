sweep: {track.support.k: [1]}
rows: [{track.support.k: [2]}]
