objects:
  RED_BALL: {shape: sphere, size: 0.05, mass: 0.1, colour: [1, 0, 0], likeness: 0.9}
  RED_BALL: {shape: cube, size: 0.05, mass: 0.2, colour: [1, 0, 0], likeness: 0.5}  # <- E206
