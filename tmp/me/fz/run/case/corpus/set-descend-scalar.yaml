#set track.support.k.x=1
name: descend into scalar
