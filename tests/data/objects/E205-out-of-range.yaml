objects:
  RED_BALL: {shape: sphere, size: 0.5, mass: 0.1, colour: [1, 0, 0], likeness: 0.9}  # <- E205
  BLUE_CUBE: {shape: cube, size: 0.05, mass: 0.2, colour: [0, 0, 1.5], likeness: 1.2}  # <- E205 E205
  GREEN_CAN: {shape: cylnder, size: 0.05, mass: -1, colour: [0, 1, 0], likeness: 0.3}  # <- E205 E205
