# Hand joint tracks plus object poses and meshes, without MANO: one .npz per clip (datasets/README.md).
#   python -m maniptrans stage=transfer data=tracks data.path=clips/ data.unit_scale=0.001 stage.sequence=null
defaults:
  - tracks_schema
  - _self_
