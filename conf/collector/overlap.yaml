# One TorchRL Collector in a background thread, one batch ahead: it collects batch k+1 with the weights of before
# update k while PPO updates on batch k (maniptrans/rl/overlap.py). On 2 cores: sim.threads=1 (physics) and the
# update on the other core.
defaults:
  - collector_schema
  - _self_

overlap: true
