primitives:
  GRASP: grasp
  STOP: stop  # café <- E014
words:
  KEEP: GRASP and STOP
