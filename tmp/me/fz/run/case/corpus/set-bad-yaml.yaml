#set track.support.k=[1, 2
name: bad value
