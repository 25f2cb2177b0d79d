primitives:
  GRASP: grasp
words:
  HOLD: GRASP
