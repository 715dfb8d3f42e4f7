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
    except ImportError as e:
        raise ImportError(f"sim.backend={name} needs extra packages: pip install -e '.[gpu]' ({e})") from None
