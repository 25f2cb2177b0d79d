primitives:
  GRASP: grasp
words  # <- E001
  KEEP: GRASP
