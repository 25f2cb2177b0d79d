# A 5 cm cube resting on a heavy flat box, and a tall can beside them:
# kb run KEEP --scene docs/scenes/cube-on-box.yaml --object cube
objects:
  - name: box
    shape: box
    sizes: [0.12, 0.12, 0.04]      # x, y, z (m)
    mass: 2.0
    colour: [0.3, 0.6, 0.3, 1]
    position: [0.27, -0.12]
  - {name: cube, on: box}          # centred on the box: its resting height follows
  - {name: can, shape: cylinder, size: 0.05, height: 0.1, colour: [0.9, 0.8, 0.1, 1],
     position: [0.27, 0.08]}
