primitives:
  GRASP: grab  # <- E009
  STOP: stop
words:
  KEEP: GRASP and STOP
