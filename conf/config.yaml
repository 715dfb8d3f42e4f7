# maniptrans: the top-level config. Pick a hand, a stage and a simulator:
#   python -m maniptrans embodiment=shadow stage=info
defaults:
  - maniptrans_schema
  - embodiment: inspire
  - stage: info
  - sim: cpu
  - _self_

seed: 0

hydra:
  job:
    chdir: false
  run:
    dir: ${maniptrans_root:}/outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${hydra:runtime.choices.stage}_${hydra:runtime.choices.embodiment}
  sweep:
    dir: ${maniptrans_root:}/outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra:runtime.choices.stage}_${hydra:runtime.choices.embodiment}
