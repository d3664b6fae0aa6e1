#set track={sleepers: 21, spacing: 0.65 m}
#set solver.newmark={beta: 0.3, gamma: 0.55}
name: mapping values
