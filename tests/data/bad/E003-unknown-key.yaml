primitive:  # <- E003
  PUSH: push
primitives:
  GRASP: {motor: grasp, glos: close the hand}  # <- E003
  STOP: stop
words:
  KEEP: {is: GRASP and STOP, gloss: hold on, firmly}  # <- E003
