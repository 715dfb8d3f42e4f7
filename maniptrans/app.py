"""Stage registry: ``stage.name -> function(cfg) -> result dict``, and the app's run entry point."""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

log = logging.getLogger("maniptrans")

Stage = Callable[[DictConfig, Path], dict[str, Any]]
STAGES: dict[str, Stage] = {}


def register_stage(name: str) -> Callable[[Stage], Stage]:
    """Register a stage function under ``name`` (duplicate names raise)."""

    def deco(fn: Stage) -> Stage:
        if name in STAGES:
            raise ValueError(f"stage '{name}' is registered twice")
        STAGES[name] = fn
        return fn

    return deco


def list_stages() -> list[str]:
    """Names of the registered stages."""
    return sorted(STAGES)


def load_embodiment_from_cfg(cfg: DictConfig):
    """The composed embodiment, validated, with the YAML it came from named in errors."""
    from maniptrans.embodiments import Embodiment
    from maniptrans.embodiments.registry import hydra_embodiment_yaml

    return Embodiment(cfg.embodiment, hydra_embodiment_yaml()).validate()


@register_stage("info")
def info_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Print the embodiment (DoF, joints and limits, keypoint map, fingertips, contact bodies, mass)."""
    emb = load_embodiment_from_cfg(cfg)
    print(emb.describe())
    return {
        "embodiment": emb.name,
        "dof": {s: emb.hand(s).num_joints for s in cfg.stage.sides},
        "joints": {s: emb.hand(s).joint_names for s in cfg.stage.sides},
        "mass_kg": {s: round(emb.hand(s).mass, 4) for s in cfg.stage.sides},
    }


@register_stage("view")
def view_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Build the scene (hands, table, objects) and render it offscreen to a PNG."""
    import mujoco

    from maniptrans.data.objects import RigidObject, load_mesh, make_mesh
    from maniptrans.export.render import RenderingUnavailable, render_png
    from maniptrans.sim.scene import build_scene

    emb = load_embodiment_from_cfg(cfg)
    print(f"{emb.name}: " + ", ".join(f"{s} {emb.hand(s).num_joints} joints" for s in cfg.stage.sides))
    objects, poses = [], []
    for i, oc in enumerate(cfg.stage.objects):
        mesh = make_mesh(oc.mesh, oc.size) if oc.mesh in ("box", "cylinder", "sphere") else load_mesh(oc.mesh)
        objects.append(RigidObject.from_mesh(f"object{i}", mesh, oc.mass))
        poses.append((list(oc.pos), [1.0, 0.0, 0.0, 0.0]))
    scene = build_scene(emb, tuple(cfg.stage.sides), objects, cfg.sim, poses)
    data = mujoco.MjData(scene.model)
    out = run_dir / cfg.stage.output
    try:
        render_png(scene.model, data, out, camera="overview", width=cfg.stage.width, height=cfg.stage.height)
    except RenderingUnavailable as e:
        log.warning("view: skipped, %s", e)
        return {"status": "skipped", "reason": str(e)}
    print(f"wrote {out}")
    return {"status": "ok", "image": str(out), "nbody": scene.model.nbody, "ngeom": scene.model.ngeom}


@register_stage("data")
def data_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Load and preprocess ``cfg.data``, write each sequence as ``.npz``, print a summary table."""
    from maniptrans.data.loaders import load_data
    from maniptrans.data.npz import save_sequence
    from maniptrans.data.summary import format_table, summarize

    seqs = load_data(cfg.data)
    out_dir = Path(cfg.stage.output_dir)
    out_dir = out_dir if out_dir.is_absolute() else run_dir / out_dir
    rows = []
    for seq in seqs:
        save_sequence(seq, out_dir / f"{seq.name}.npz")
        rows.append(summarize(seq))
    print(format_table(rows))
    print(f"wrote {len(seqs)} sequences to {out_dir}")
    return {"output_dir": str(out_dir), "sequences": rows}


def run(cfg: DictConfig) -> dict[str, Any]:
    """Run the stage ``cfg.stage.name``: save the resolved config, run, save ``result.json``."""
    from hydra.core.hydra_config import HydraConfig

    run_dir = Path(HydraConfig.get().runtime.output_dir) if HydraConfig.initialized() else Path.cwd()
    run_dir.mkdir(parents=True, exist_ok=True)
    OmegaConf.save(cfg, run_dir / "resolved_config.yaml", resolve=True)
    name = cfg.stage.name
    if name not in STAGES:
        raise KeyError(f"unknown stage '{name}'; registered stages: {list_stages()}")
    result = STAGES[name](cfg, run_dir)
    tmp = run_dir / "result.json.tmp"
    tmp.write_text(json.dumps(result, indent=2, default=str))
    tmp.replace(run_dir / "result.json")
    log.info("stage %s done; outputs in %s", name, run_dir)
    return result
