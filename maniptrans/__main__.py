"""``python -m maniptrans``: the Hydra app. See README for stages and config groups."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering; must be set before mujoco is imported

import logging  # noqa: E402

import hydra  # noqa: E402
from omegaconf import DictConfig  # noqa: E402

from maniptrans.config import conf_dir, register_configs  # noqa: E402

register_configs()


@hydra.main(version_base="1.3", config_path=str(conf_dir()), config_name="config")
def main(cfg: DictConfig) -> None:
    """Compose the config and run the selected stage."""
    logging.getLogger("OpenGL").setLevel(logging.WARNING)
    from maniptrans.app import run

    run(cfg)


def cli() -> None:
    """The console entry point: ``stage.resume=<dir>|last`` continues that run in its own dir, then the app."""
    import sys

    from maniptrans.resume import resume_overrides

    sys.argv[1:] = resume_overrides(sys.argv[1:])
    main()


if __name__ == "__main__":
    cli()
