# Evaluate methods like the paper's Table 1 (E_r, E_t, E_j, E_ft, success rates): deterministic rollouts from frame 0,
# scored and written to table.md, table.csv and rollouts.csv in the run dir.
# Default: Retarget-Only on the sequences of data=... with objects (the bundled samples).
# Overrides:
#   'stage.methods=[retarget_only]'                built-in methods (stage.methods=[] for checkpoints alone)
#   'stage.checkpoints=[outputs/<run dir>,b.pt]'   residual checkpoints, run dirs (result.json names the checkpoint),
#                                                  sweep dirs or globs; each is rolled out on the sequence it was
#                                                  trained on, with the env/sim/object settings it was trained with,
#                                                  and its row is named by its meta (maniptrans, rl_only, ...)
#   'stage.checkpoints={maniptrans:[outputs/<sweep dir>]}'   the same with the row named explicitly
#   'stage.sequences=[grasp_lift_box]'             which sequences of data=... the built-in methods run on (default:
#                                                  all with objects; stage.hand_only=true adds those without)
#   stage.noise_sigma=0.01                         robustness study: N(0, sigma^2) (m) on the reference hand keypoints,
#                                                  seeded by stage.noise_seed; errors are measured against the clean
#                                                  reference unless stage.score_clean=false
#   stage.max_frames=30                            shorter rollouts (quick checks)
# env.task applies to sequences with objects; sequences without objects use the imitator task.
defaults:
  - evaluate_schema
  - _self_

run: maniptrans.app.evaluate_stage  # the stage: a function (cfg, run_dir) -> result dict

methods: [retarget_only]
checkpoints: []
env:
  task: residual
  training: false
