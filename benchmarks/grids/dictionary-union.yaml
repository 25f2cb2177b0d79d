# The paper's union alone on a grounded dictionary (benchmarks/bench_dictionary.py): one run,
# its time, memory and figures (the whole WordNet, docs/dictionary.md).
union: {model: dictionary}
