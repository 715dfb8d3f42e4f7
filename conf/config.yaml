# maniptrans: the top-level config. Pick a hand, a stage and a simulator:
#   python -m maniptrans embodiment=shadow stage=info
defaults:
  - maniptrans_schema
  - embodiment: inspire
  - stage: transfer
  - recipe: null  # a named set of measured departures for the residual stages, e.g. recipe=capture
  - sim: cpu
  - data: npz
  - algo: ppo_cpu
  - collector: sync
  - logger: tensorboard
  - _self_

seed: 0

hydra:
  job:
    chdir: false
  run:
    dir: ${output_root:}/${now:%Y-%m-%d}/${now:%H-%M-%S}_${hydra:runtime.choices.stage}_${hydra:runtime.choices.embodiment}_${run_id:}
  sweep:
    dir: ${output_root:}/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}_${run_id:}
    subdir: ${hydra.job.num}_${hydra:runtime.choices.stage}_${hydra:runtime.choices.embodiment}
  help:
    app_name: maniptrans
    header: |-
      maniptrans: transfer human hand-object motion to dexterous robot hands (ManipTrans in MuJoCo).
      Usage: python -m maniptrans [group=option ...] [key=value ...]   (-m for a sweep, --cfg job to print)
      Options named *_schema are the typed schemas the YAMLs build on, not choices.
    footer: |-
      With no overrides it runs the main job (stage=transfer): the bundled grasp-and-lift sample onto the Inspire
      hand. Other stages: stage=info prints a hand, stage=view renders the scene; data, imitator, residual,
      evaluate, export, render. Docs: README.md.
