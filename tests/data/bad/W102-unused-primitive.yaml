primitives:
  GRASP: grasp
  STOP: stop
  SMILE: smile  # <- W102
words:
  KEEP: GRASP and STOP
