primitives:
  GRASP: grasp
  STOP: stop
  GRASP: grasp  # <- E005
words:
  KEEP: GRASP and STOP
