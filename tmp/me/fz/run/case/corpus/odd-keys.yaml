track: {"": 1, "support.k": 2}
