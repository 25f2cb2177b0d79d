# The default grid (net.readings.DEFAULT_GRID) and 'rehearsal, sweeps', which costs 11 plain
# training runs: python benchmarks/bench_readings.py --grid benchmarks/grids/full.yaml
union: {}
union, RMSE over words: {rmse: words}
mean: {combine: mean}
steps: {combine: steps}
steps, half-on is on: {combine: steps, threshold: 0.25}
no bias: {bias: false}
sweeps: {iteration: sweep, record_every: 500}
rehearsal, union: {rehearse: true}
rehearsal, mean: {rehearse: true, combine: mean}
rehearsal, steps: {rehearse: true, combine: steps}
rehearsal, steps, half-on is on: {rehearse: true, combine: steps, threshold: 0.25}
rehearsal, no bias: {rehearse: true, bias: false}
rehearsal, sweeps: {rehearse: true, iteration: sweep, record_every: 500}
