objects:
  RED_BALL: {shape: sphere, size: 0.05, colour: [1, 0, 0], likeness: 0.9}  # <- E208
