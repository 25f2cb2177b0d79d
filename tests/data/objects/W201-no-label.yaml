objects:
  RED_BALL: {shape: sphere, size: 0.05, mass: 0.1, colour: [1, 0, 0], likeness: 0.9}
  MYSTERY_BOX: {shape: cube, size: 0.05, mass: 0.2, colour: [0.5, 0.5, 0.5]}  # <- W201
