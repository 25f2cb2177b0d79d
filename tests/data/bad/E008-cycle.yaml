primitives:
  GRASP: grasp
words:
  KEEP: HOLD and GRASP  # <- E008
  HOLD: KEEP
  SELF: SELF and GRASP  # <- E008
  A: GRASP and B  # <- E008
  B: C
  C: A and D
  D: B
