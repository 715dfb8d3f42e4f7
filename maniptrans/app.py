"""The built-in stages (each named by the ``run`` key of its ``conf/stage/<name>.yaml``) and the app's run entry
point, which calls the function ``stage.run`` names."""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from maniptrans.atomic import temp_path

log = logging.getLogger("maniptrans")

Stage = Callable[[DictConfig, Path], dict[str, Any]]


def stage_function(stage_cfg: DictConfig) -> Stage:
    """The function ``stage.run`` names (``module.function``, ``(cfg, run_dir) -> result dict``).

    Raises:
        ValueError: ``stage.run`` is missing or does not import (the message names the key and the stage).
    """
    from maniptrans.config import import_target

    if not stage_cfg.get("run"):
        raise ValueError(
            f"stage.run: missing for stage '{stage_cfg.get('name')}': its conf/stage YAML names the stage's function "
            "as module.function, e.g. run: maniptrans.app.info_stage"
        )
    return import_target(stage_cfg.run, "stage.run")


def load_embodiment_from_cfg(cfg: DictConfig):
    """The composed embodiment, validated, with the YAML it came from named in errors."""
    from maniptrans.embodiments import Embodiment
    from maniptrans.embodiments.registry import hydra_embodiment_yaml

    return Embodiment(cfg.embodiment, hydra_embodiment_yaml()).validate()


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


def imitator_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Train one imitator (stage 1) for ``stage.side`` on the hands of ``cfg.data``."""
    from maniptrans.data.loaders import load_data
    from maniptrans.data.preprocess import single_side
    from maniptrans.envs.config import evaluation_env_config
    from maniptrans.envs.reference import retargeted_inits
    from maniptrans.envs.tracking import TrackingEnv
    from maniptrans.rl.train import (
        IMITATOR_BASE_OBSERVATIONS,
        TrainingRun,
        build_imitator_policy,
        init_actor_from,
        train,
    )

    emb = load_embodiment_from_cfg(cfg)
    side = cfg.stage.side
    seqs = [single_side(s, side) for s in load_data(cfg.data)]
    if not seqs:
        raise ValueError(
            f"data '{cfg.data.name}' gave no sequences for the imitator: all filtered out, or shorter than "
            f"data.preprocess.min_frames={cfg.data.preprocess.min_frames} (see the warnings above)"
        )
    n_held = max(1, len(seqs) // 10) if len(seqs) > 1 else 0  # the last 10% are held out for evaluation
    held_out = seqs[len(seqs) - n_held :] if n_held else seqs
    train_seqs = seqs[: len(seqs) - n_held] if n_held else seqs
    inits = retargeted_inits(emb, train_seqs, [side])
    base = str(cfg.stage.get("base", "none"))
    env_cfg = cfg.stage.env
    if base in IMITATOR_BASE_OBSERVATIONS:  # the base reads an observation group (the retargeted action)
        from maniptrans.envs.config import env_config_with
        from maniptrans.envs.tasks import with_base_observations

        task = with_base_observations(env_cfg.task, IMITATOR_BASE_OBSERVATIONS[base][0])
        env_cfg = env_config_with(env_cfg, task=task)
    env = TrackingEnv(emb, train_seqs, env_cfg, cfg.sim, [side], inits, cfg.objects)
    policy = build_imitator_policy(env, cfg.algo.network, base)
    init_from = cfg.stage.get("init_from")
    if init_from:
        init_actor_from(policy, init_from, str(side), emb.name, cfg.algo.network)
    # evaluation envs are small and short-lived: not worth compiling their terms
    eval_cfg = evaluation_env_config(env_cfg, len(held_out))

    def eval_env():
        return TrackingEnv(
            emb, held_out, eval_cfg, cfg.sim, [side], retargeted_inits(emb, held_out, [side]), cfg.objects
        )

    meta = {"task": "imitator", "embodiment": emb.name, "side": str(side), "sequences": [s.name for s in train_seqs]}
    meta.update(base=base, env_task=env.task.config)
    if init_from:
        meta["init_from"] = str(init_from)
    resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
    result = train(
        TrainingRun(env, policy, cfg.algo, cfg.collector, cfg.logger, cfg.stage, run_dir, meta, resolved, eval_env)
    )
    print(
        f"imitator ({emb.name}, {side}): {result['frames']} frames in {result['wall_s']} s, "
        f"held-out E_j {result['eval']['E_j_cm']:.2f} cm, E_ft {result['eval']['E_ft_cm']:.2f} cm; "
        f"checkpoint {result['checkpoint']}"
    )
    return result


def transfer_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """The main job: the residual stage on a bundled sample with the bundled imitators, then deterministic
    rollouts of the trained policy and of Retarget-Only, scored (Table 1), exported (DexManipNet), rendered (MP4)
    and plotted (tracking errors, training curves), as ``stage.outputs`` asks. In dataset mode
    (``stage.output_dir`` or ``stage.num_shards`` > 1), every sequence of one shard of ``data``
    (``maniptrans.dataset_transfer``)."""
    from maniptrans.dataset_transfer.runner import dataset_mode, transfer_shard

    if dataset_mode(cfg.stage):
        return transfer_shard(cfg, run_dir, load_embodiment_from_cfg(cfg), transfer_sequence)
    return transfer_sequence(cfg, run_dir)


def transfer_sequence(cfg: DictConfig, run_dir: Path, seq=None, embodiment=None) -> dict[str, Any]:
    """Train, roll out, score and write the outputs of one sequence (``seq``, or ``stage.sequence`` of ``data``)
    into ``run_dir``; see :func:`transfer_stage`. Returns the training result with ``report`` added."""
    from maniptrans.eval.baselines import RetargetOnlyPolicy
    from maniptrans.export.report import write_report

    start = time.perf_counter()
    trained = _train_residual(cfg, run_dir, seq, embodiment)
    trained_at = time.perf_counter()
    result, seq = trained.result, trained.seq
    retarget_env = trained.make_env()  # Retarget-Only on the same sequence and task, for comparison
    methods = {
        trained.meta["method"]: (trained.make_env, trained.actor),
        "retarget_only": (lambda: retarget_env, RetargetOnlyPolicy(retarget_env)),
    }
    report = write_report(
        methods,
        seq,
        trained.embodiment,
        run_dir,
        outputs=list(cfg.stage.outputs),
        objects_cfg=cfg.objects,
        sim_cfg=cfg.sim,
    )
    result["report"] = report
    result["objects"] = trained.objects
    # wall time (s): loading, retargeting, building the scene and the policy; training; rollouts and outputs
    result["phases_s"] = {
        "setup": round(trained_at - start - result["wall_s"], 2),
        "train": result["wall_s"],
        "report": round(time.perf_counter() - trained_at, 2),
    }
    print(f"\ntransfer of '{seq.name}' to {trained.embodiment.name} (deterministic rollouts):")
    print(report["table_markdown"])
    print(f"outputs in {run_dir}:")
    for name, path in report["files"].items():
        print(f"  {name:<16}{path}")
    return result


@dataclass
class TrainedResidual:
    """What the residual stage trained, for the stages that go on from it."""

    result: dict[str, Any]
    actor: Any
    embodiment: Any
    seq: Any
    meta: dict[str, Any]
    make_env: Callable[..., Any]  # (**env changes) -> a fresh one-env evaluation env of the trained task
    objects: list[dict[str, Any]]  # per simulated object: name, mass (kg), largest extent (m)


def select_sequence(cfg: DictConfig, seqs: list) -> Any:
    """The sequence ``stage.sequence`` names in ``seqs`` (default: the first with objects).

    Raises:
        ValueError: ``seqs`` is empty, or holds no such sequence with objects (the message lists the names).
    """
    wanted = cfg.stage.sequence
    chosen = [s for s in seqs if (s.name == wanted if wanted else s.object_names)]
    if not seqs:
        raise ValueError(
            f"data '{cfg.data.name}' (data.path={cfg.data.get('path')}) gave no sequences: all filtered out, or "
            f"shorter than data.preprocess.min_frames={cfg.data.preprocess.min_frames} (see the warnings above)"
        )
    if not chosen:
        names = [s.name for s in seqs]
        raise ValueError(
            f"stage.sequence={wanted!r}: no such sequence with objects in data '{cfg.data.name}' (available: {names})"
        )
    return chosen[0]


def _train_residual(cfg: DictConfig, run_dir: Path, seq=None, emb=None) -> TrainedResidual:
    from maniptrans.data.articulated import whole_mesh
    from maniptrans.data.loaders import load_data
    from maniptrans.envs.config import evaluation_env_config
    from maniptrans.envs.reference import hand_inits
    from maniptrans.envs.tracking import TrackingEnv
    from maniptrans.retarget import kinematic_floor, retarget_sequence
    from maniptrans.rl.train import (
        IMITATOR_BASES,
        RESIDUAL_BASES,
        TrainingRun,
        build_residual_policy,
        residual_task,
        train,
    )

    emb = emb or load_embodiment_from_cfg(cfg)
    seq = seq if seq is not None else select_sequence(cfg, load_data(cfg.data))
    retargeted = retarget_sequence(seq, emb, sides=seq.sides)
    inits = [hand_inits(retargeted)]
    floor = kinematic_floor(retargeted)
    base = cfg.stage.base
    env_cfg = cfg.stage.env
    paths = {"right": cfg.stage.imitator_ckpt.right, "left": cfg.stage.imitator_ckpt.left}
    if base not in IMITATOR_BASES:
        paths = {}
    # the groups the base reads (the retargeted action, the wrist PD) and those its imitators read
    task = residual_task(env_cfg.task, base, paths, seq.sides)
    if task is not env_cfg.task:
        from maniptrans.envs.config import env_config_with

        env_cfg = env_config_with(env_cfg, task=task)
    env = TrackingEnv(emb, [seq], env_cfg, cfg.sim, seq.sides, inits, cfg.objects)
    policy = build_residual_policy(env, cfg.algo.network, paths, base=base)
    algo = OmegaConf.merge(cfg.algo, {"warmup_epochs": max(cfg.algo.warmup_epochs, cfg.stage.warmup_epochs)})

    def make_env(**changes):
        eval_cfg = evaluation_env_config(env_cfg, 1, **changes)
        return TrackingEnv(emb, [seq], eval_cfg, cfg.sim, seq.sides, inits, cfg.objects)

    meta = {
        "task": "residual",
        "env_task": env.task.config,
        "base": str(base),
        "method": RESIDUAL_BASES[base],
        "embodiment": emb.name,
        "sides": seq.sides,
        "sequence": seq.name,
        "imitators": paths,
    }
    resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
    result = train(
        TrainingRun(env, policy, algo, cfg.collector, cfg.logger, cfg.stage, run_dir, meta, resolved, make_env)
    )
    result["retarget_floor"] = floor
    print(
        f"residual ({emb.name}, {seq.name}): {result['frames']} frames in {result['wall_s']} s, "
        f"eval reached-end rate {result['eval']['reached_end_rate']:.2f}; checkpoint {result['checkpoint']}\n"
        f"kinematic retargeting, no physics (the floor of the errors): E_j {floor['E_j_cm']:.2f} cm, "
        f"E_ft {floor['E_ft_cm']:.2f} cm"
    )
    m = env.scene.model
    objects = [
        {"name": name, "mass_kg": float(m.body_subtreemass[o.body]), "size_m": float(max(whole_mesh(o.obj).extents))}
        for name, o in env.scene.objects.items()
    ]
    return TrainedResidual(result, policy.actor, emb, seq, meta, make_env, objects)


def residual_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Train a residual policy (stage 2) on one sequence of ``cfg.data`` on top of frozen imitators (or, with
    ``stage.base``, on the retargeted action or on nothing: the Retarget+Residual and RL-Only baselines)."""
    return _train_residual(cfg, run_dir).result


def collect_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Merge a dataset transfer (``stage.output_dir``) into one DexManipNet dataset, ``leaderboard.csv``,
    ``summary.md`` and plots, and print its progress; ``stage.watch`` refreshes until nothing is left to run."""
    from maniptrans.dataset_transfer.collect import collect, progress_line, watch
    from maniptrans.dataset_transfer.runner import resolve_output_dir

    out = resolve_output_dir(cfg.stage.output_dir, "")
    result = watch(out, cfg.stage.watch) if cfg.stage.watch else collect(out)
    if not cfg.stage.watch:
        print(progress_line(result["progress"]))
    print(f"merged dataset: {result['dataset']['root']} ({len(result['dataset']['sequences'])} sequences)")
    for name, path in result["files"].items():
        print(f"  {name:<16}{path}")
    return result


def evaluate_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Deterministic rollouts of each method (baselines, trained checkpoints), scored like the paper's Table 1."""
    from maniptrans.eval.evaluate import run_evaluation

    return run_evaluation(cfg, run_dir, load_embodiment_from_cfg(cfg))


def export_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Roll out a policy (a built-in method or a residual checkpoint) and write a DexManipNet dataset."""
    from maniptrans.export.stage import run_export

    return run_export(cfg, run_dir, load_embodiment_from_cfg(cfg))


def render_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """A rollout of a built-in method to ``rollout.mp4`` and ``tracking_errors.png``; ``stage.run_dir``'s
    TensorBoard curves to ``training_curves.png``."""
    from maniptrans.export.render_stage import run_render

    return run_render(cfg, run_dir, load_embodiment_from_cfg(cfg))


def run(cfg: DictConfig) -> dict[str, Any]:
    """Run the stage ``cfg.stage.run`` names: check the config's values, save it resolved, run, save
    ``result.json``."""
    import torch

    from maniptrans.validation import validate_config

    validate_config(cfg)
    stage = stage_function(cfg.stage)  # a bad stage.run fails before the run starts (no config saved, no result)
    from maniptrans.sim.mujoco_log import route_mujoco_warnings

    route_mujoco_warnings()  # into the run's log

    torch.manual_seed(cfg.seed)  # network initialisation and action sampling; envs seed from stage.env.seed
    from maniptrans.config import available_cores

    torch.set_num_threads(cfg.sim.threads or available_cores())
    from hydra.core.hydra_config import HydraConfig

    run_dir = Path(HydraConfig.get().runtime.output_dir) if HydraConfig.initialized() else Path.cwd()
    run_dir.mkdir(parents=True, exist_ok=True)
    if cfg.stage.get("resume") and (run_dir / "resolved_config.yaml").is_file():
        from maniptrans.resume import check_resume_config

        check_resume_config(run_dir, cfg)
    OmegaConf.save(cfg, run_dir / "resolved_config.yaml", resolve=True)
    name = cfg.stage.name
    result = stage(cfg, run_dir)
    tmp = temp_path(run_dir / "result.json")
    tmp.write_text(json.dumps(result, indent=2, default=str))
    tmp.replace(run_dir / "result.json")
    log.info("stage %s done; outputs in %s", name, run_dir)
    return result
