hidden: 8 # Ã(
