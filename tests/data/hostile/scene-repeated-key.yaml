object:
  mass: 0.1
  mass: 2.5
