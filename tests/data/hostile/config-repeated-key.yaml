hidden: 8
hidden: 12
