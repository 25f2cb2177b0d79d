# Two 5 cm cubes 1.5 cm apart: kb run GRASP --scene docs/scenes/two-cubes.yaml --object red
# takes the red one; the blue one must stay where it is.
objects:
  - {name: red, shape: cube, size: 0.05, colour: [0.85, 0.1, 0.1, 1], position: [0.26, -0.10]}
  - {name: blue, shape: cube, size: 0.05, colour: [0.1, 0.2, 0.9, 1], position: [0.26, -0.165]}
