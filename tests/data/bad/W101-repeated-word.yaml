primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRASP and STOP and GRASP  # <- W101
