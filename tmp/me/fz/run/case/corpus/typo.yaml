track:
  suport:
    k: 50 MN/m
