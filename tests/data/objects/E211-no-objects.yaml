name: empty
objects:  # <- E211
