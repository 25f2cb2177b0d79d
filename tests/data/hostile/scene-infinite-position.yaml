object: {position: [.inf, -.inf]}
