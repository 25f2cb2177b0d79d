learning_rate: .inf
