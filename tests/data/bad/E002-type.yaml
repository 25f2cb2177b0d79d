primitives:
  GRASP: grasp
  STOP: stop
  HOLD: [GRASP, STOP]  # <- E002
words:
  KEEP: {is: {GRASP: STOP}}  # <- E002
  TAKE: {is: GRASP, gloss: [take, it]}  # <- E002
