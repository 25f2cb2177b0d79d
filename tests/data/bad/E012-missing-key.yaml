primitives:
  GRASP: grasp
  STOP: stop
words:
  KEEP: {gloss: hold on}  # <- E012
  WAIT: GRASP and STOP
