primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: GRASP and STOP
HOLD: GRASP  # <- E001
  GIVE: STOP and GRASP
  TAKE: KEEP and GRAPS  # <- E004
