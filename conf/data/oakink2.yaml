# oakink2 in its official layout; point data.path at it and data.mano_model_dir at your MANO model files.
defaults:
  - oakink2_schema
  - _self_
