name: nothing here  # <- E015 W103
