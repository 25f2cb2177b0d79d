hidden: !!str 8
