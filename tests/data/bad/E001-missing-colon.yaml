primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP GRASP and STOP  # <- E001
  HOLD: KEEP and GRASP
  PICK: HOLD and STOP and GRAPS  # <- E004
