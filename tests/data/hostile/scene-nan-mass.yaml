object: {mass: .nan}
