table: {size: [0.2, 0.2]}
object: {position: [0.9, 0.5]}
