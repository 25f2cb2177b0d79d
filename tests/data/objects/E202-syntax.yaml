objects:
  RED_BALL: {shape: sphere, size: 0.05, mass: 0.1, colour: [1, 0, 0], likeness: 0.9  # <- E202
  BLUE_CUBE: {shape: cube}
