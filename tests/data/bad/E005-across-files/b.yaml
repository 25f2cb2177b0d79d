words:
  HOLD: KEEP
  KEEP: GRASP  # <- E005
