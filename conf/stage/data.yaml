# Load, preprocess and write sequences (.npz) to the run directory; print a summary table.
defaults:
  - data_schema
  - _self_
