primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRASP: STOP  # <- E001
