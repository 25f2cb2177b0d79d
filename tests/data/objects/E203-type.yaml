objects:
  RED_BALL: {shape: sphere, size: small, mass: 0.1, colour: [1, 0, 0], likeness: 0.9}  # <- E203
  BLUE_CUBE: {shape: cube, size: 0.05, mass: 0.2, colour: blue, likeness: 0.2}  # <- E203
