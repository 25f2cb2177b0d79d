primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRASP and STOP
  STOP: GRASP  # <- E006
