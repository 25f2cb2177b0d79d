momentun: 0.5
