#set a..b=1
name: bad path
