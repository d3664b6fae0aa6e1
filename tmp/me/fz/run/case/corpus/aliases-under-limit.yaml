sweep: {track.support.k: [1, 2, 3, 4]}
rows: [{track.support.k: 5}, {track.support.k: 6}, {track.support.k: 7}, {track.support.k: 8}]
assessment: [&a [x, x, x, x, x, x, x, x, x, x], &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a], &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b], [*c, *c, *c, *c, *c, *c, *c]]
