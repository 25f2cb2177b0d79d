primitive:  # <- E003
  GRASP: grasp
  STOP: stop
  PUSH: push
words:
  KEEP: GRASP and STOP
  GIVE: PUSH and STOP
  HOLD: KEEP and GIVE
