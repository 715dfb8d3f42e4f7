"""Simulation: the scene builder and the batched backends (``sim.backend``: cpu or warp)."""

from __future__ import annotations

import importlib

#: backend name -> "module:class" (imported on first use, so that the GPU backend's packages stay optional)
BACKENDS = {"cpu": "maniptrans.sim.cpu:CPUBackend", "warp": "maniptrans.sim.warp:WarpBackend"}


def backend_class(name: str):
    """The backend class registered as ``name``.

    Raises:
        KeyError: unknown name.
        ImportError: its packages are not installed (the message says which extra to install).
    """
    if name not in BACKENDS:
        raise KeyError(f"unknown sim.backend '{name}'; available: {sorted(BACKENDS)}")
    module, cls = BACKENDS[name].split(":")
    try:
        return getattr(importlib.import_module(module), cls)
    except ModuleNotFoundError as e:
        if e.name and e.name.split(".")[0] == "maniptrans":
            raise  # our own module is missing: a broken install, not a missing extra
        raise ImportError(f"sim.backend={name} needs extra packages: pip install -e '.[gpu]' ({e})") from None
