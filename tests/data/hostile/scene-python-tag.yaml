object: !!python/object/apply:os.system [echo owned]
