hidden: &h 8
record_every: *h
