"""Tiny PPO settings and a one-call ``train`` for integration tests (a few iterations, no progress bar)."""

from __future__ import annotations

from omegaconf import OmegaConf

from maniptrans.config import AlgoConfig, CollectorConfig, LoggerConfig, NetworkConfig
from maniptrans.rl.train import TrainingRun, train


def tiny_algo(minibatch_size: int = 64):
    """PPO with a 32-unit network, 1 epoch, horizon 8, no early stop."""
    return OmegaConf.structured(
        AlgoConfig(
            network=NetworkConfig(encoder=[], trunk=[32], log_std_init=-1.0),
            epochs=1,
            horizon=8,
            minibatch_size=minibatch_size,
            early_stop_slope=None,
        )
    )


def train_tiny(env, policy, stage, run_dir, meta, resolved=None, algo=None):
    """:func:`maniptrans.rl.train.train` with :func:`tiny_algo`, the sync collector and no evaluation env."""
    collector, logger = OmegaConf.structured(CollectorConfig()), OmegaConf.structured(LoggerConfig(progress=False))
    algo = algo if algo is not None else tiny_algo()
    return train(TrainingRun(env, policy, algo, collector, logger, stage, run_dir, meta, resolved or {}))
