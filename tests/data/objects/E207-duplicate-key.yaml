objects:
  RED_BALL: {shape: sphere, size: 0.05, mass: 0.1, mass: 0.3, colour: [1, 0, 0], likeness: 0.9}  # <- E207
name: one
name: two  # <- E207
