primitives:
  GRASP: grasp
    STOP: stop  # <- E001
words:
  KEEP: GRASP and STOP
