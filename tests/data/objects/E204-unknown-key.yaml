objects:
  RED_BALL: {shape: sphere, size: 0.05, mass: 0.1, color: [1, 0, 0], likeness: 0.9}  # <- E204 E208
  BLUE_CUBE: {shape: cube, size: 0.05, mass: 0.2, colour: [0, 0, 1], likness: 0.2}  # <- E204 W201
helt_out: [RED_BALL]  # <- E204
