object: {shape: cube}
