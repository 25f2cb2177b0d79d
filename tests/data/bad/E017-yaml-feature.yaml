primitives:
  GRASP: !!null grasp  # <- E017
  STOP: &stop stop  # <- E017
words:
  KEEP: GRASP and STOP
  HOLD: *stop  # <- E017
