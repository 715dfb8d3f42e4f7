# arctic in its official layout; point data.path at it and data.mano_model_dir at your MANO model files.
defaults:
  - arctic_schema
  - _self_
