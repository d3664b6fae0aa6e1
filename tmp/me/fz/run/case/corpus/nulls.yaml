name:
track: {support: {k: null}}
ground: {receivers: []}
