"""Shared fixtures: the reference folder (../shared) and small helpers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("MANIPTRANS_REFERENCE", ROOT.parent / "shared"))


@pytest.fixture(scope="session")
def shared() -> Path:
    """The reference folder with vendor hand models and human data; tests skip when it is absent."""
    if not (SHARED / "assets" / "hands").is_dir():
        pytest.skip(f"reference folder not found at {SHARED} (set MANIPTRANS_REFERENCE to its path)")
    return SHARED


@pytest.fixture(scope="session")
def root() -> Path:
    """The repository root."""
    return ROOT


@pytest.fixture(scope="module")
def gl():
    """Skip when no offscreen OpenGL context can be made (MUJOCO_GL=egl needs Mesa's EGL)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='.1'/></worldbody></mujoco>")
    try:
        mujoco.Renderer(model, 32, 32).close()
    except Exception as e:  # noqa: BLE001 - any GL failure means: no rendering here
        pytest.skip(f"offscreen rendering unavailable: {e}")


@pytest.fixture(scope="module")
def one_torch_thread():
    """Small batches are dispatch-bound: one torch thread is as fast and does not fight other jobs for cores."""
    import torch

    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)
