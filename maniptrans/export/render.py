"""Offscreen rendering with MuJoCo (EGL or OSMesa), failing with a clear message where no GL works."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from maniptrans.atomic import temp_path


class RenderingUnavailable(RuntimeError):
    """No OpenGL backend could create an offscreen context."""


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """An offscreen renderer, or :class:`RenderingUnavailable` naming the backend that failed."""
    backend = os.environ.get("MUJOCO_GL", "<unset>")
    try:
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        return mujoco.Renderer(model, height=height, width=width)
    except Exception as e:
        raise RenderingUnavailable(
            f"offscreen rendering failed with MUJOCO_GL={backend}: {e}. Install EGL (Debian: libegl1, "
            "libgl1-mesa-dri) or OSMesa (libosmesa6) and set MUJOCO_GL=egl or osmesa before starting."
        ) from None


def render_png(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    path: str | Path,
    camera: str | int = -1,
    width: int = 640,
    height: int = 480,
) -> Path:
    """Render one frame to a PNG (written to a temporary name, then renamed).

    Args:
        model: compiled model.
        data: its state (``mj_forward`` is called here).
        path: output ``.png``.
        camera: camera name or id; -1 for the free camera.
        width: pixels.
        height: pixels.

    Returns:
        The written path.

    """
    from PIL import Image

    renderer = make_renderer(model, width, height)
    try:
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, camera=camera)
        pixels = renderer.render()
    finally:
        renderer.close()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path, keep_suffix=True)
    Image.fromarray(np.asarray(pixels)).save(tmp)
    tmp.replace(path)
    return path
