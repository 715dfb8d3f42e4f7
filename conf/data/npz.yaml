# Sequences in the project's .npz format; default: the bundled samples.
defaults:
  - npz_schema
  - _self_

path: ${maniptrans_root:}/datasets/samples
