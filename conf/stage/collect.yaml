# Merge a dataset transfer (stage=transfer with stage.output_dir or stage.num_shards) into one DexManipNet dataset
# (<output_dir>/dexmanipnet), leaderboard.csv, summary.md and plots, and print done / failed / running / pending
# counts with an ETA. It works while shards still run; stage.watch=30 refreshes until nothing is left to run.
#   python -m maniptrans stage=collect stage.output_dir=outputs/transfers/<data>_<hand>
defaults:
  - collect_schema
  - _self_

run: maniptrans.app.collect_stage  # the stage: a function (cfg, run_dir) -> result dict
