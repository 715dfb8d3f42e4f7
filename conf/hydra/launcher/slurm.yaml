# SLURM through submitit (pip install -e '.[cluster]'): one array task per shard, requeued on preemption or time
# out; a requeued job skips its done sequences and resumes the others from their last checkpoint.
#   python -m maniptrans -m data=... stage.num_shards=64 'stage.shard=range(64)' hydra/launcher=slurm \
#     hydra.launcher.partition=<your partition> [hydra.launcher.account=...] stage.output_dir=/shared/fs/transfer
# Set partition (and account/qos where your cluster needs them); stage.output_dir must be on a file system every
# node sees (NFS, Lustre: POSIX flock must work there).
defaults:
  - submitit_slurm

partition: null  # required on most clusters: set it on the command line
cpus_per_task: 2  # one shard per task; sim.threads=0 uses these cores (the task's cpuset)
mem_gb: 8  # per job; measure your largest sequence (/usr/bin/time -v) and adjust
timeout_min: 240  # per job; with max_num_timeout the job is requeued and continues
max_num_timeout: 10  # requeues after a time out (preemptions are requeued without limit by submitit)
signal_delay_s: 120
tasks_per_node: 1
array_parallelism: 256  # shards running at once
