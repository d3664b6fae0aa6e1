#set track.support.k=200 MN/m
#set track.unsupported.count=2
#set vehicle.speed=200 km/h
name: overrides
track: {sleepers: 41}
