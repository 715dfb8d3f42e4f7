# Synthetic hand-object sequences made by maniptrans.data.synthetic (deterministic from the seed).
defaults:
  - synthetic_schema
  - _self_
