primitives:
  GRASP: {motor: grasp, motor: close_hand}  # <- E007
words:
  HOLD: GRASP
words:  # <- E007
  KEEP: GRASP
