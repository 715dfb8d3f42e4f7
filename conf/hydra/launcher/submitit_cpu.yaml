# submitit's local executor (real submitit, no SLURM): a quick check of a SLURM sweep on one machine.
#   python -m maniptrans -m data=... stage.num_shards=4 'stage.shard=range(4)' hydra/launcher=submitit_cpu sim.threads=1
# It starts every job at once and does not limit their cores (cpus_per_task is a SLURM setting): give each job
# one thread (sim.threads=1), or fewer shards than cores.
defaults:
  - submitit_local

timeout_min: 240
