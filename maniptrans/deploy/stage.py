"""``stage=deploy``: exported rollouts to real-robot commands, checked by a replay (see ``conf/stage/deploy.yaml``).

Per rollout, into ``<output_dir>/<sequence folder>/`` (every file written under a temporary name, then renamed):

- ``trajectory.npz``: controller ticks ``times`` (s); per side ``<side>_arm_q`` / ``<side>_arm_dq`` ``(K, n)``
  with ``<side>_arm_joints``; ``<side>_hand_angles`` (rad) and ``<side>_hand_commands`` (vendor units)
  ``(K, A)`` with ``<side>_hand_actuators`` and ``<side>_command_unit``; ``<side>_base_pos`` / ``_base_quat``
  and ``<side>_mount_pos`` / ``_mount_quat``;
- ``trajectory_<side>.csv``: the same per side, one row per tick (time, arm joints, hand commands);
- ``metrics.json``: the fit's fingertip error, the IK's errors and reachability, the limits' margins, and the
  replay's object errors against the reference and against the floating-hand rollout;
- ``errors.png`` (per-frame errors) and ``replay.mp4``.
"""

from __future__ import annotations

import csv
import io
import logging
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig
from tqdm import tqdm

from maniptrans.atomic import temp_path
from maniptrans.deploy.arm import ArmConfig, arm_limits, load_arm
from maniptrans.deploy.arm_ik import ArmTrajectory, Placement, solve_arm_trajectories
from maniptrans.deploy.coupling import Coupling, coupling
from maniptrans.deploy.hand_fit import HandFit, fit_hand
from maniptrans.deploy.replay import build_replay_scene, floating_contact_wrench, object_errors, replay
from maniptrans.embodiments import Embodiment, Hand
from maniptrans.envs.config import EnvConfig
from maniptrans.eval.metrics import quat_angle_deg
from maniptrans.eval.rollout import SIDE_TAGS, Rollout
from maniptrans.geometry import axis_rotations_matrix, matrix_to_quat
from maniptrans.sim.scene import build_scene

log = logging.getLogger(__name__)
#: the env's moving average of joint targets and wrist commands (the rollouts do not record it)
ACTION_ALPHA = EnvConfig.action_alpha


def deploy_stage(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Fit, solve, replay and write every selected rollout (see the module docstring)."""
    from maniptrans.app import load_embodiment_from_cfg
    from maniptrans.export.dexmanipnet import (
        file_filter_alpha,
        read_file,
        sequence_dir_name,
        sequence_files,
        unfiltered,
    )

    st = cfg.stage
    emb = load_embodiment_from_cfg(cfg)
    extra = tuple(d for d in os.environ.get("MANIPTRANS_CONF_DIRS", "").split(os.pathsep) if d)
    arm = load_arm(st.arm, extra)
    stored = []
    for path in sequence_files(st.rollouts, st.sequence):  # published rollouts are low-pass filtered: undo it, so
        alpha = file_filter_alpha(path)  # that the hand, the object and the actions are in step again
        stored += [(unfiltered(r, alpha), ok) for r, ok in read_file(path, st.which)]
    if not stored:
        raise SystemExit(f"{st.rollouts}: no {st.which} rollouts (stage.which=all takes failed ones too)")
    out_root = Path(st.output_dir) if st.output_dir else run_dir / "deploy"
    per_sequence: dict[str, int] = {}
    results = {}
    for rollout, _ in tqdm(stored, desc="deploy", unit="rollout", disable=not cfg.logger.progress):
        if rollout.embodiment != emb.name:
            raise SystemExit(
                f"{st.rollouts}: rollout '{rollout.sequence}' is of embodiment '{rollout.embodiment}'; "
                f"run with embodiment={rollout.embodiment}"
            )
        n = per_sequence.get(rollout.sequence, 0)
        if n >= st.max_rollouts:
            continue
        per_sequence[rollout.sequence] = n + 1
        name = sequence_dir_name(rollout.sequence, list(rollout.hands)) + (f"_{n}" if n else "")
        results[name] = deploy_rollout(rollout, emb, arm, st, cfg.sim, cfg.objects, out_root / name)
        r = results[name]
        log.info(
            "%s: fit tip error %.2f mm, IK %.2f mm / %.2f deg (%.0f%% reachable), replay E_t %.2f cm "
            "(floating hand %.2f cm), E_r %.1f deg",
            name,
            r["fit"]["tip_error_mm_mean"],
            r["ik"]["pos_error_mm_mean"],
            r["ik"]["rot_error_deg_mean"],
            100 * r["ik"]["reachable"],
            r["replay"]["E_t_cm"],
            r["floating"]["E_t_cm"],
            r["replay"]["E_r_deg"],
        )
    return {"outputs": str(out_root), "sequences": results}


def default_mount_quat(hand: Hand) -> np.ndarray:
    """The hand root's orientation in the flange frame that points the fingers along the flange's z axis
    (shortest arc from the root-frame direction of the mean fingertip at the default pose)."""
    f = hand.fingertips(hand.default_pose()[None])[0].mean(0).double()
    f = f / f.norm()
    z = torch.tensor([0.0, 0.0, 1.0], dtype=torch.float64)
    v, c = torch.linalg.cross(f, z), float(f @ z)
    if c < -1 + 1e-9:  # opposite: half a turn about x
        return np.array([0.0, 1.0, 0.0, 0.0])
    q = torch.cat([torch.tensor([1.0 + c], dtype=torch.float64), v])
    return (q / q.norm()).numpy()


def placement(hand: Hand, side_cfg, base_pos=None, base_yaw=None) -> Placement:
    """The :class:`Placement` of one side from its config (base given here or by the config)."""
    rot = side_cfg.get("mount_rotation", None)
    if rot:
        mount_quat = matrix_to_quat(axis_rotations_matrix([(r.axis, r.deg) for r in rot])).numpy()
    else:
        mount_quat = default_mount_quat(hand)
    pos = base_pos if base_pos is not None else side_cfg.base_pos
    yaw = math.radians(base_yaw if base_yaw is not None else side_cfg.base_yaw)
    return Placement(
        np.asarray(pos, dtype=np.float64),
        np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]),
        np.asarray(list(side_cfg.mount_pos), dtype=np.float64),
        np.asarray(mount_quat, dtype=np.float64),
    )


def search_base(
    hand: Hand, side: str, side_cfg, arm: ArmConfig, target: tuple, rate: float, tolerance
) -> tuple[list[float], float]:
    """A base position and yaw (deg) for one arm: the candidate behind the hand's path (0.35-0.65 m back, 0-0.3 m
    outwards, facing the path's centre) whose IK reaches the most ticks, then with the smallest mean error."""
    times, pos, quat = target
    centre = pos.mean(0)
    sx = 1.0 if side == "right" else -1.0
    best, best_key = None, None
    for back in (0.35, 0.5, 0.65):
        for out in (0.0, 0.15, 0.3):
            base = [float(centre[0] + sx * out), float(centre[1] - back), 0.0]
            yaw = math.degrees(math.atan2(centre[1] - base[1], centre[0] - base[0]))
            pl = placement(hand, side_cfg, base, yaw)
            tr = solve_arm_trajectories({side: (arm, pl)}, {side: target}, rate / 3, tuple(tolerance))[side]
            key = (float(tr.reachable.mean()), -float(tr.pos_error.mean() + 0.01 * tr.rot_error.mean()))
            if best_key is None or key > best_key:
                best, best_key = (base, yaw), key
    return best


def deploy_rollout(
    rollout: Rollout, emb: Embodiment, arm: ArmConfig, st, sim, objects_cfg, out_dir: Path
) -> dict[str, Any]:
    """Fit, solve, replay and write one rollout; returns its metrics (also written to ``metrics.json``)."""
    from maniptrans.export.manifest import atomic_write_json
    from maniptrans.export.plots import plot_replay_errors
    from maniptrans.export.video import rollout_objects, write_mp4

    sides = list(rollout.hands)
    fps, T = rollout.fps, len(next(iter(rollout.hands.values())).q)
    times = np.arange(T) / fps
    couplings: dict[str, Coupling] = {s: coupling(emb.hand(s)) for s in sides}
    setpoints = pd_targets(rollout, emb, ACTION_ALPHA)
    if setpoints is None:
        log.warning("%s: no actions stored; fitting the measured joints (they do not squeeze)", rollout.sequence)
        setpoints = {s: rollout.hands[s].q for s in sides}
    fits: dict[str, HandFit] = {
        s: fit_hand(emb.hand(s), couplings[s], setpoints[s], st.fit_smoothness, st.fit_iterations) for s in sides
    }
    targets = {s: (times, rollout.hands[s].state[:, :3], rollout.hands[s].state[:, 3:7]) for s in sides}
    arms = {}
    for s in sides:
        side_cfg = st[s]
        base, yaw = side_cfg.base_pos, side_cfg.base_yaw
        if base is None or yaw is None:
            found = search_base(emb.hand(s), s, side_cfg, arm, targets[s], st.rate, st.ik_tolerance)
            base, yaw = base if base is not None else found[0], yaw if yaw is not None else found[1]
        arms[s] = (arm, placement(emb.hand(s), side_cfg, base, yaw))
    traj = solve_arm_trajectories(arms, targets, st.rate, tuple(st.ik_tolerance), collision_margin=st.collision_margin)
    ticks = traj[sides[0]].times
    drive = {s: _at(times, fits[s].angles, ticks) for s in sides}
    objs = rollout_objects(rollout, objects_cfg)
    poses = [(o.state[0, :3], o.state[0, 3:7]) for o in rollout.objects]
    training_scene = build_scene(emb, tuple(sides), objs, sim, poses)
    wrench, resim = None, None
    if st.wrench_feedforward and rollout.actions is not None:
        wrench, resim = floating_contact_wrench(training_scene, rollout, setpoints, sim, ACTION_ALPHA)
    scene = build_replay_scene(emb, arms, couplings, objs, poses, sim, training_scene, st.arm_frequency)
    res = replay(
        scene,
        traj,
        ticks,
        drive,
        {s: fits[s].joints[0] for s in sides},
        T,
        fps,
        object_velocities=[o.state[0, 7:13] for o in rollout.objects],
        render=(480, 640) if st.video else None,
        contact_wrench=wrench,
    )
    metrics = _metrics(rollout, fits, traj, res, arm)
    if resim is not None:  # how exactly the re-simulation that gave the wrench reproduced the rollout
        sim_pos = np.stack([o.state[:, :3] for o in rollout.objects], 1)
        metrics["replay"]["resimulation_object_error_cm"] = float(np.linalg.norm(resim - sim_pos, axis=-1).max() * 100)
    out_dir.mkdir(parents=True, exist_ok=True)
    _write_npz(out_dir / "trajectory.npz", ticks, traj, fits, couplings, drive)
    for s in sides:
        _write_csv(out_dir / f"trajectory_{s}.csv", ticks, traj[s], couplings[s], drive[s])
    plot_replay_errors(
        out_dir / "errors.png",
        res.times,
        np.array(metrics["per_frame"]["replay_E_t_cm"]),
        np.array(metrics["per_frame"]["floating_E_t_cm"]),
        {SIDE_TAGS[s]: (t.times, t.pos_error, t.rot_error) for s, t in traj.items()},
        {SIDE_TAGS[s]: f.tip_error.mean(-1) for s, f in fits.items()},
    )
    if res.images:
        write_mp4(res.images, out_dir / "replay.mp4", fps)
        metrics["video"] = str(out_dir / "replay.mp4")
    atomic_write_json(out_dir / "metrics.json", metrics)
    return metrics


def pd_targets(rollout: Rollout, emb: Embodiment, alpha: float) -> dict[str, np.ndarray] | None:
    """The finger PD setpoints ``(T, n)`` per side that produced the rollout, rebuilt from its actions.

    The env maps each joint action to ``lower + (a + 1) / 2 (upper - lower)`` and moves the setpoint there by a
    moving average (``alpha``), starting from the first frame's joints. Where the simulated hand squeezed, the
    setpoint lies inside the object and the measured joints stop at its surface: a position-controlled real hand
    needs the setpoint. None when the rollout has no actions (an export without them).
    """
    if rollout.actions is None:
        return None
    out, col = {}, 0
    for side, hr in rollout.hands.items():
        n = hr.q.shape[1]
        lim = emb.hand(side).joint_limits.double().numpy()
        a = np.clip(rollout.actions[:, col + 6 : col + 6 + n].astype(np.float64), -1.0, 1.0)
        goal = lim[:, 0] + (a + 1.0) / 2.0 * (lim[:, 1] - lim[:, 0])
        target = np.empty_like(goal)
        target[0] = hr.q[0]
        for t in range(1, len(goal)):
            target[t] = np.clip(target[t - 1] + alpha * (goal[t] - target[t - 1]), lim[:, 0], lim[:, 1])
        out[side] = target
        col += 6 + n
    return out


def _at(times: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``values (T, A)`` linearly interpolated from ``times`` to ``at``."""
    return np.stack([np.interp(at, times, values[:, k]) for k in range(values.shape[1])], axis=1)


def _metrics(rollout: Rollout, fits, traj: dict[str, ArmTrajectory], res, arm: ArmConfig) -> dict[str, Any]:
    ref_pos = np.stack([o.ref_pos for o in rollout.objects], 1)
    ref_quat = np.stack([o.ref_quat for o in rollout.objects], 1)
    sim_pos = np.stack([o.state[:, :3] for o in rollout.objects], 1)
    sim_quat = np.stack([o.state[:, 3:7] for o in rollout.objects], 1)
    e_t, e_r = object_errors(res.object_pos, res.object_quat, ref_pos, ref_quat)
    f_t, f_r = object_errors(sim_pos, sim_quat, ref_pos, ref_quat)
    d_t, d_r = object_errors(res.object_pos, res.object_quat, sim_pos, sim_quat)
    pos_lim, vel_lim = arm_limits(arm)
    arm_q = np.concatenate([t.q for t in traj.values()])
    arm_dq = np.concatenate([t.dq for t in traj.values()])
    margin = np.minimum(arm_q - pos_lim[:, 0], pos_lim[:, 1] - arm_q)
    tip = np.concatenate([f.tip_error for f in fits.values()])
    hand_err = [
        np.linalg.norm(res.hand_pos[s] - rollout.hands[s].state[:, :3], axis=-1).mean() * 100 for s in rollout.hands
    ]
    hand_rot = [quat_angle_deg(res.hand_quat[s], rollout.hands[s].state[:, 3:7]).mean() for s in rollout.hands]
    return {
        "sequence": rollout.sequence,
        "frames": int(len(res.times)),
        "fit": {"tip_error_mm_mean": float(tip.mean() * 1000), "tip_error_mm_max": float(tip.max() * 1000)},
        "ik": {
            "pos_error_mm_mean": float(np.mean([t.pos_error.mean() for t in traj.values()]) * 1000),
            "pos_error_mm_max": float(max(t.pos_error.max() for t in traj.values()) * 1000),
            "rot_error_deg_mean": float(np.mean([t.rot_error.mean() for t in traj.values()])),
            "rot_error_deg_max": float(max(t.rot_error.max() for t in traj.values())),
            "reachable": float(np.mean([t.reachable.mean() for t in traj.values()])),
            "joint_limit_margin_rad_min": float(margin.min()),
            "velocity_fraction_max": float((np.abs(arm_dq) / vel_lim).max()),
            "bases": {
                s: {"pos": t.placement.base_pos.tolist(), "quat": t.placement.base_quat.tolist()}
                for s, t in traj.items()
            },
        },
        "replay": {
            "E_t_cm": float(e_t.mean()),
            "E_r_deg": float(e_r.mean()),
            "E_t_vs_floating_cm": float(d_t.mean()),
            "E_r_vs_floating_deg": float(d_r.mean()),
            "hand_root_error_cm": float(np.mean(hand_err)),
            "hand_root_error_deg": float(np.mean(hand_rot)),
            "diverged_at": res.diverged_at,
        },
        "floating": {"E_t_cm": float(f_t.mean()), "E_r_deg": float(f_r.mean())},
        "per_frame": {
            "replay_E_t_cm": e_t.tolist(),
            "floating_E_t_cm": f_t.tolist(),
            "hand_root_error_cm": {
                s: (np.linalg.norm(res.hand_pos[s] - rollout.hands[s].state[:, :3], axis=-1) * 100).tolist()
                for s in rollout.hands
            },
        },
    }


def _write_npz(path: Path, ticks, traj, fits, couplings, drive) -> None:
    arrays: dict[str, Any] = {"times": ticks}
    for s, t in traj.items():
        c = couplings[s]
        arrays.update(
            {
                f"{s}_arm_joints": np.array(t.joint_names),
                f"{s}_arm_q": t.q,
                f"{s}_arm_dq": t.dq,
                f"{s}_ik_pos_error": t.pos_error,
                f"{s}_ik_rot_error_deg": t.rot_error,
                f"{s}_hand_actuators": np.array(c.actuator_names),
                f"{s}_hand_angles": drive[s],
                f"{s}_hand_commands": c.commands(drive[s]),
                f"{s}_command_unit": np.array(c.command_unit),
                f"{s}_fit_tip_error": fits[s].tip_error,
                f"{s}_base_pos": t.placement.base_pos,
                f"{s}_base_quat": t.placement.base_quat,
                f"{s}_mount_pos": t.placement.mount_pos,
                f"{s}_mount_quat": t.placement.mount_quat,
            }
        )
    tmp = temp_path(path, keep_suffix=True)
    with open(tmp, "wb") as f:
        np.savez(f, **arrays)
    tmp.replace(path)


def _write_csv(path: Path, ticks, t: ArmTrajectory, c: Coupling, angles: np.ndarray) -> None:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["time_s", *t.joint_names, *[f"hand_{a}" for a in c.actuator_names]])
    for k, tk in enumerate(ticks):
        w.writerow([f"{tk:.4f}", *[f"{v:.6f}" for v in t.q[k]], *[f"{v:.3f}" for v in c.commands(angles[k])]])
    tmp = temp_path(path)
    tmp.write_text(buf.getvalue())
    tmp.replace(path)
