primitives:
  GRASP: grasp
words:
  KEEP:  # <- E010
  HOLD: []  # <- E010
  TAKE: {is: "  "}  # <- E010
  USE: GRASP
