primitives:
  GRASP: ~  # <- E016
  STOP:  # <- E016
  PUSH: {gloss: move it away}  # <- E016
words:
  KEEP: GRASP and STOP and PUSH
