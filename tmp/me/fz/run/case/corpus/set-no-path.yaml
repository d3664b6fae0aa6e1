#set =1
#set track.support.k
name: no path
