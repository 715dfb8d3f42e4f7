# Load, preprocess and write sequences (.npz) to the run directory; print a summary table.
defaults:
  - data_schema
  - _self_

run: maniptrans.app.data_stage  # the stage: a function (cfg, run_dir) -> result dict
