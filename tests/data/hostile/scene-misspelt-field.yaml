object:
  frition: 0.5
