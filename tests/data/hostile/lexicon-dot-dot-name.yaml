name: ../../victim
primitives: {GRASP: grasp, STOP: stop}
words: {KEEP: GRASP and STOP}
