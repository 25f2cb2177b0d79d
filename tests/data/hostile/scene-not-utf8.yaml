object:
  shape: cube ÿþ
