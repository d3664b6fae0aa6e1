track:
	sleepers: 21
