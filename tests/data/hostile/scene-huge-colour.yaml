object: {colour: [1e308, 0, 0, 1]}
