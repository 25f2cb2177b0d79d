momentum: .nan
