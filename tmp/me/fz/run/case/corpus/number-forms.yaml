track: {sleepers: 0x15, spacing: .6, support: {k: 5e+7 N/m}, unsupported: {count: 1.0, first: auto, gap: +1.5 mm}}
