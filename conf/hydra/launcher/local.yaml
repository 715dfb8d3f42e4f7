# One machine, every core: one single-thread job per core with joblib (pip install -e '.[cluster]').
#   python -m maniptrans -m data=... stage.num_shards=8 'stage.shard=range(8)' hydra/launcher=local
# Each job's threads: joblib sets OMP_NUM_THREADS to cores / n_jobs in its workers, and sim.threads=0 follows it
# (maniptrans.config.available_cores). Shards beyond n_jobs wait for a free worker.
defaults:
  - joblib

n_jobs: -1  # all cores; set it lower to keep cores free
prefer: processes
