# Roll out a policy and write a DexManipNet dataset: <output_dir>/sequences/<id>_<rh|lh|bih>/{rollouts.hdf5,
# seq_info.json} and <output_dir>/manifest.json (datasets/README.md describes the layout).
# Default: Retarget-Only (no checkpoint) on the sequences of data=... with objects (the bundled samples).
# Overrides:
#   stage.checkpoint=outputs/<run dir>      a trained residual policy (.pt, run dir, sweep dir or glob), rolled out
#                                           on the sequence it was trained on with its training settings
#   'stage.sequences=[grasp_lift_box]'      which sequences of data=... stage.method runs on (default: all with
#                                           objects; stage.hand_only=true adds those without)
#   stage.filter_alpha=null                 publish the raw rollouts (default: low-pass filtered, alpha 0.4)
#   stage.output_dir=/data/dexmanipnet      write there; rerunning into it skips complete sequences
#   stage.overwrite=true                    redo complete sequences too
#   stage.max_frames=30                     shorter rollouts (quick checks)
defaults:
  - export_schema
  - _self_

run: maniptrans.app.export_stage  # the stage: a function (cfg, run_dir) -> result dict

method: retarget_only
env:
  task: residual
  training: false
