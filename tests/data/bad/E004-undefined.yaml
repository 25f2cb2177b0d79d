primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRAPS and STOP  # <- E004
  HOLD: [KEEP, WAIT, GRASP]  # <- E004
