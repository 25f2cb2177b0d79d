primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRASP, STOP  # <- E013
  HOLD: is GRASP and STOP  # <- E013
  TAKE: GRASP STOP  # <- E013
  WAIT: STOP and  # <- E013
  USE: and GRASP  # <- E013
  HAVE: GRASP and STOP
