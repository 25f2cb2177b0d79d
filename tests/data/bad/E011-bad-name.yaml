primitives:
  grasp: grasp  # <- E011
  STOP: stop
  2ND: push  # <- E011
words:
  KEEP: Stop and STOP  # <- E011
  HOLD: [STOP, "GRASP STOP"]  # <- E011
