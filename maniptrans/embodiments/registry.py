"""A plain registry of embodiment plugins: every ``<conf>/embodiment/*.yaml`` is one hand."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from maniptrans.config import conf_dir
from maniptrans.embodiments.embodiment import Embodiment, load_embodiment_yaml

#: environment variable: more config roots (``os.pathsep``-separated) whose ``embodiment/*.yaml`` are registered,
#: e.g. to run the contract tests on your own hand: ``MANIPTRANS_CONF_DIRS=myproject/conf pytest tests/contract``
CONF_DIRS_ENV = "MANIPTRANS_CONF_DIRS"


def env_conf_dirs() -> list[Path]:
    """The config roots named by :data:`CONF_DIRS_ENV`."""
    return [Path(p) for p in os.environ.get(CONF_DIRS_ENV, "").split(os.pathsep) if p]


def list_embodiments(extra_conf_dirs: Iterable[str | Path] = ()) -> dict[str, Path]:
    """Registered hands, ``{name: yaml path}``, from this project's ``conf/``, any extra config roots and those
    in ``$MANIPTRANS_CONF_DIRS``.

    Raises:
        ValueError: two config roots define the same name.

    """
    found: dict[str, Path] = {}
    for root in [conf_dir(), *map(Path, extra_conf_dirs), *env_conf_dirs()]:
        for yaml in sorted((Path(root) / "embodiment").glob("*.yaml")):
            if yaml.stem in found and found[yaml.stem].resolve() != yaml.resolve():
                raise ValueError(f"embodiment '{yaml.stem}' is defined twice: {found[yaml.stem]} and {yaml}")
            found[yaml.stem] = yaml
    return found


def load_embodiment(name: str, extra_conf_dirs: Iterable[str | Path] = (), validate: bool = True) -> Embodiment:
    """Load a registered hand by name (see :func:`list_embodiments`)."""
    registry = list_embodiments(extra_conf_dirs)
    if name not in registry:
        raise KeyError(f"unknown embodiment '{name}'; registered: {sorted(registry)}")
    return load_embodiment_yaml(registry[name], validate=validate)


def hydra_embodiment_yaml() -> Path | None:
    """The YAML file Hydra composed ``embodiment`` from in the running app, or None outside an app."""
    from hydra.core.hydra_config import HydraConfig

    if not HydraConfig.initialized():
        return None
    hc = HydraConfig.get()
    choice = hc.runtime.choices.get("embodiment")
    for src in hc.runtime.config_sources:
        if src.schema != "file":
            continue
        candidate = Path(src.path) / "embodiment" / f"{choice}.yaml"
        if candidate.exists():
            return candidate
    return None
