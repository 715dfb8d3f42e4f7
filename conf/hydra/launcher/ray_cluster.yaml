# Ray (pip install -e '.[ray]'): a local Ray instance by default, or an existing cluster with
# hydra.launcher.ray.init.address=auto (run on its head node) or ray://<head>:10001.
#   python -m maniptrans -m data=... stage.num_shards=32 'stage.shard=range(32)' hydra/launcher=ray_cluster
# A task lost with its node is retried (max_retries) and skips the done sequences of its shard.
defaults:
  - ray

ray:
  init:
    address: null  # null: start a local Ray instance; auto: join the cluster this node belongs to
  remote:
    num_cpus: 1  # one single-thread shard per core (Ray sets OMP_NUM_THREADS to it; sim.threads=0 follows)
    max_retries: 3
