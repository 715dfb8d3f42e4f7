"""The rollout record: one episode of a robot hand (or two) tracking a reference, as plain numpy arrays.

Everything downstream of a rollout reads this record and nothing else: the metrics (``eval/metrics.py``), the
DexManipNet export (``export/dexmanipnet.py``), videos and plots. Another method's output converted to it is scored
by the same code. Frame 0 is the state right after the reset at ``start_frame`` of the reference; frame ``i`` is the
state after ``i`` control steps, compared with reference frame ``start_frame + i``. Units: metres, radians, seconds;
quaternions wxyz; world frame. An articulated object (a base and a part on one hinge or slide, issue #16) also
carries its joint value, simulated and reference (rad for a hinge, m for a slide); a rigid one has None there.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SIDE_TAGS = {"right": "rh", "left": "lh"}


@dataclass
class HandRollout:
    """One simulated hand over ``T`` frames.

    Attributes:
        side: ``"right"`` or ``"left"``.
        joint_names: the ``n`` actuated joints, in the order of ``q``.
        body_names: the ``B`` bodies of the hand, in the order of ``joint_state``.
        q: ``(T, n)`` joint angles (rad).
        dq: ``(T, n)`` joint velocities (rad/s).
        state: ``(T, 13)`` root pose and velocity: position (m), quaternion, linear (m/s) and angular (rad/s) velocity.
        joint_state: ``(T, B, 13)`` the same for every body of the hand.
        tip_force: ``(T, 5, 3)`` net contact force (N) on each contact body from the objects.
        keypoints: ``(T, P, 3)`` simulated points of the keypoint map (wrist included).
        ref_keypoints: ``(T, P, 3)`` their reference positions.
        tips: ``(T, 5, 3)`` simulated fingertips (thumb, index, middle, ring, pinky).
        ref_tips: ``(T, 5, 3)`` reference fingertips.
        human_keypoints: ``(T, 21, 3)`` the reference human keypoints (REFERENCE.md order), for drawing.
    """

    side: str
    joint_names: list[str]
    body_names: list[str]
    q: np.ndarray
    dq: np.ndarray
    state: np.ndarray
    joint_state: np.ndarray
    tip_force: np.ndarray
    keypoints: np.ndarray
    ref_keypoints: np.ndarray
    tips: np.ndarray
    ref_tips: np.ndarray
    human_keypoints: np.ndarray

    @property
    def tag(self) -> str:
        """``"rh"`` or ``"lh"`` (the DexManipNet suffix)."""
        return SIDE_TAGS[self.side]


@dataclass
class ObjectRollout:
    """One manipulated object over ``T`` frames.

    The pose is the base's for an articulated object; its part's joint value is in ``articulation``.

    Attributes:
        name: object name in the sequence.
        mesh_path: its mesh (file path or primitive URI), as the sequence gives it (an articulated object's base).
        state: ``(T, 13)`` simulated pose and velocity (as :attr:`HandRollout.state`).
        ref_pos: ``(T, 3)`` reference position (m).
        ref_quat: ``(T, 4)`` reference orientation (wxyz).
        articulation: ``(T,)`` simulated joint value of the part (rad for a hinge, m for a slide); None for a
            rigid object.
        ref_articulation: ``(T,)`` its reference value (same units); None for a rigid object.
        joint_type: ``"hinge"`` or ``"slide"`` for an articulated object, ``""`` for a rigid one.
        part_mesh_path: the part's mesh, as the sequence gives it (``""``: rigid, or not known).
        joint: the sequence's joint description (:func:`maniptrans.data.articulated.joint_json`; ``""``: rigid, or
            not known), enough with the two meshes to rebuild the object for rendering.
    """

    name: str
    mesh_path: str
    state: np.ndarray
    ref_pos: np.ndarray
    ref_quat: np.ndarray
    articulation: np.ndarray | None = None
    ref_articulation: np.ndarray | None = None
    joint_type: str = ""
    part_mesh_path: str = ""
    joint: str = ""

    @property
    def articulated(self) -> bool:
        """A part on a joint (its joint value was recorded)."""
        return self.articulation is not None


@dataclass
class Rollout:
    """One episode.

    Attributes:
        sequence: reference sequence name.
        embodiment: hand name (``conf/embodiment`` YAML).
        method: what produced it (``"maniptrans"``, ``"retarget_only"``, ...).
        fps: control frequency (Hz).
        start_frame: reference frame of frame 0.
        seq_len: frames in the reference sequence.
        terminated: the episode ended early (a termination fired, or the simulation diverged).
        hands: per side, in simulation order.
        objects: the manipulated objects (empty for hand-only sequences).
        actions: ``(T, A)`` the action applied to reach each frame (row 0 is zeros).
        reward: ``(T,)`` the reward received on reaching each frame (row 0 is zero).
        description: free text (the sequence's description).
        failure: the terminations that ended the episode early, comma-separated (``"contact"``, ``"hand,object"``,
            ``"diverged"``); empty when it was not terminated.
    """

    sequence: str
    embodiment: str
    method: str
    fps: float
    start_frame: int
    seq_len: int
    terminated: bool
    hands: dict[str, HandRollout]
    objects: list[ObjectRollout] = field(default_factory=list)
    actions: np.ndarray | None = None
    reward: np.ndarray | None = None
    description: str = ""
    failure: str = ""

    @property
    def num_frames(self) -> int:
        """``T``."""
        return int(next(iter(self.hands.values())).q.shape[0])

    @property
    def bimanual(self) -> bool:
        """Two hands."""
        return len(self.hands) == 2


# --------------------------------------------------------------------------------------------- recording
def _finite_difference_velocity(pos: np.ndarray, quat: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """World-frame linear and angular velocities ``(T, ..., 3)`` of poses ``(T, ..., 3)``, ``(T, ..., 4)``.

    Backward differences over ``dt`` (s): frame ``i`` gets ``(x_i - x_{i-1}) / dt`` and the rotation vector of
    ``q_i q_{i-1}^*`` over ``dt``; frame 0 repeats frame 1 (zeros for a single frame).
    """
    lin, ang = np.zeros_like(pos), np.zeros_like(pos)
    if pos.shape[0] < 2:
        return lin, ang
    lin[1:] = (pos[1:] - pos[:-1]) / dt
    a, b = quat[1:], quat[:-1]
    # q_rel = a * conj(b), wxyz
    w = a[..., :1] * b[..., :1] + (a[..., 1:] * b[..., 1:]).sum(-1, keepdims=True)
    v = -a[..., :1] * b[..., 1:] + b[..., :1] * a[..., 1:] - np.cross(a[..., 1:], b[..., 1:])
    v = np.where(w < 0, -v, v)  # shortest arc
    s = np.linalg.norm(v, axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, np.abs(w))
    axis = np.divide(v, s, out=np.zeros_like(v), where=s > 1e-12)
    ang[1:] = axis * angle / dt
    lin[0], ang[0] = lin[1], ang[1]
    return lin, ang


def _sequence_info(env, sequences) -> list[tuple[dict[str, tuple[str, str, str]], str]]:
    """Per bank sequence: ``({object: (mesh path, part mesh path, joint)}, description)`` (empty strings without the
    sequences)."""
    sequences = sequences if sequences is not None else getattr(env, "sequences", None)
    if sequences is None:
        return [({n: ("", "", "") for n in env.bank.object_names}, "") for _ in env.bank.names]
    if [s.name for s in sequences] != list(env.bank.names):
        raise ValueError(
            f"record_rollouts: sequences {[s.name for s in sequences]} are not the env's {list(env.bank.names)}"
        )
    return [
        (
            {
                n: (s.objects[n].mesh_path, s.objects[n].part_mesh_path or "", s.objects[n].joint or "")
                for n in s.object_names
            },
            s.description,
        )
        for s in sequences
    ]


def record_rollouts(env, policy, method: str, max_frames: int | None = None, sequences=None) -> list[Rollout]:
    """Deterministic rollouts of ``policy`` in ``env``: one episode per environment, as :class:`Rollout` records.

    ``env`` is a :class:`~maniptrans.envs.tracking.TrackingEnv` built with ``training=False``, so env ``i`` plays
    sequence ``i % S`` of its reference bank from frame 0. The policy acts in TorchRL's deterministic mode without
    gradients. Each env's record ends at its first ``done`` (that frame included; later steps of the batch do not
    change it): ``terminated`` is True when a termination fired before the last reference frame. A simulation that
    diverged ends one frame earlier (its last state is not physical) and counts as terminated. A rollout that fires
    a termination only after frame ``T - 1 - env.cfg.success_margin`` (4) is not terminated and its record ends at
    that frame: the official code counts an episode that reaches it without failing as a success (REFERENCE.md
    section 6), and our training episodes' ``reached_end`` does the same.

    Body velocities in ``joint_state`` are backward finite differences of the body poses over the control step
    ``env.dt`` (frame 0 repeats frame 1); root, joint and object velocities are the simulator's. With articulated
    objects (``env.num_articulated > 0``) each one's simulated joint value (``env.state.art_q``) and reference
    (``env.reference(t)["art_q"]``) are recorded too.

    Args:
        env: the environment (``training=False``).
        policy: ``td -> td`` writing ``"action"`` (a TorchRL actor or a baseline such as ``RetargetOnlyPolicy``).
        method: the name stored in each record (``"retarget_only"``, ``"maniptrans"``, ...).
        max_frames: record at most this many frames per episode (default: the whole reference).
        sequences: the env's sequences in bank order, for object mesh paths and descriptions (default: the env's
            ``sequences`` attribute when it has one; otherwise these fields stay empty).

    Returns:
        ``num_envs`` rollouts, in env order.
    """
    import torch
    from tensordict.nn import InteractionType, set_interaction_type
    from torchrl.envs.utils import step_mdp

    if env.cfg.training:
        raise ValueError("record_rollouts needs an env built with training=False (deterministic start frames)")
    N, sides = env.cfg.num_envs, list(env.sides)
    info = _sequence_info(env, sequences)
    frames: list[dict[str, np.ndarray]] = []

    def snapshot(action: torch.Tensor | None, reward: torch.Tensor | None) -> dict[str, np.ndarray]:
        s, ref, b = env.state, env.reference(env.t, extra=("joints",)), env.backend
        out = {
            "root": torch.cat([s.root_pos, s.root_quat, s.root_lin_vel, s.root_ang_vel], -1),  # (N, H, 13)
            "q": s.q,
            "dq": s.dq,
            "tip_force": s.contact_force,
            "keypoints": s.points,
            "ref_keypoints": ref["points"],
            "tips": s.tips,
            "ref_tips": ref["tips"],
            "human": ref["joints"],
            "action": torch.zeros(N, env.action_dim) if action is None else action,
            "reward": torch.zeros(N) if reward is None else reward.reshape(N),
        }
        for side in sides:
            bodies = torch.as_tensor(env.scene.hands[side].bodies, dtype=torch.long)
            out[f"xpos_{side}"] = b.xpos[:, bodies]
            out[f"xquat_{side}"] = b.xquat[:, bodies]
        if env.num_objects:
            out["obj"] = torch.cat([s.obj_pos, s.obj_quat, s.obj_lin_vel, s.obj_ang_vel], -1)  # (N, K, 13)
            out["ref_obj_pos"], out["ref_obj_quat"] = ref["obj_pos"], ref["obj_quat"]
        if env.num_articulated:
            out["art_q"], out["ref_art_q"] = s.art_q, ref["art_q"]  # (N, A)
        return {k: v.detach().double().cpu().numpy().copy() for k, v in out.items()}

    with torch.no_grad(), set_interaction_type(InteractionType.DETERMINISTIC):
        td = env.reset()
        frames.append(snapshot(None, None))
        seq_ids = env.seq.clone()
        last = np.full(N, -1)  # index of each env's last recorded frame (-1: still running)
        terminated = np.zeros(N, dtype=bool)
        failure = [""] * N
        fail_keys = [k for k in env.observation_spec["info"].keys() if k.startswith("fail_")]
        horizon = int(env.bank.length[seq_ids].max()) - 1
        if max_frames is not None:
            horizon = min(horizon, max(int(max_frames) - 1, 0))
        for step in range(1, horizon + 1):
            td = policy(td)
            action = td["action"].detach().clone()
            td = env.step(td)
            nxt = td["next"]
            frames.append(snapshot(action, nxt["reward"]))
            done = nxt["done"].reshape(N).cpu().numpy()
            term = nxt["terminated"].reshape(N).cpu().numpy()
            diverged = nxt["info", "diverged"].reshape(N).cpu().numpy()
            new = (last < 0) & done
            last[new] = np.where(diverged[new], step - 1, step)
            terminated[new] = term[new]
            fired = {k: nxt["info", k].reshape(N).cpu().numpy() for k in fail_keys}
            for i in np.flatnonzero(new & term):
                names = [k.removeprefix("fail_") for k in fail_keys if fired[k][i]] + ["diverged"] * bool(diverged[i])
                failure[i] = ",".join(names)
            if (last >= 0).all():
                break
            td = step_mdp(td)
        last[last < 0] = len(frames) - 1  # cut by max_frames
        success_frame = env.bank.length[seq_ids].numpy() - 1 - env.cfg.success_margin
        late = terminated & (last > success_frame)  # failed only after reaching the episode's success frame
        terminated[late], last[late] = False, success_frame[late]
        for i in np.flatnonzero(late):
            failure[i] = ""
    stacked = {k: np.stack([f[k] for f in frames]) for k in frames[0]}  # (T, N, ...)
    return [
        _rollout_of(env, i, stacked, int(last[i]) + 1, bool(terminated[i]), failure[i], method, info) for i in range(N)
    ]


def _rollout_of(
    env, i: int, x: dict[str, np.ndarray], T: int, terminated: bool, failure: str, method: str, info
) -> Rollout:
    """The record of env ``i`` from the stacked snapshots ``x`` (``(T_all, N, ...)``), first ``T`` frames."""
    seq = int(env.seq[i])
    model = env.scene.model
    hands = {}
    for h, side in enumerate(env.sides):
        hi = env.scene.hands[side]
        pos, quat = x[f"xpos_{side}"][:T, i], x[f"xquat_{side}"][:T, i]
        lin, ang = _finite_difference_velocity(pos, quat, env.dt)
        hands[side] = HandRollout(
            side=side,
            joint_names=list(hi.hand.joint_names),
            body_names=[model.body(int(b)).name.removeprefix(hi.prefix) for b in hi.bodies],
            q=x["q"][:T, i, h],
            dq=x["dq"][:T, i, h],
            state=x["root"][:T, i, h],
            joint_state=np.concatenate([pos, quat, lin, ang], -1),
            tip_force=x["tip_force"][:T, i, h],
            keypoints=x["keypoints"][:T, i, h],
            ref_keypoints=x["ref_keypoints"][:T, i, h],
            tips=x["tips"][:T, i, h],
            ref_tips=x["ref_tips"][:T, i, h],
            human_keypoints=x["human"][:T, i, h],
        )
    meshes, description = info[seq]
    # articulated objects: column a of art_q is the a-th of env.bank.articulated (object order)
    arts = {name: a for a, name in enumerate(env.bank.articulated)} if env.num_articulated else {}
    objects = []
    for k, name in enumerate(env.bank.object_names if env.num_objects else []):
        mesh, part_mesh, joint = meshes.get(name, ("", "", ""))
        o = ObjectRollout(
            name=name,
            mesh_path=mesh,
            state=x["obj"][:T, i, k],
            ref_pos=x["ref_obj_pos"][:T, i, k],
            ref_quat=x["ref_obj_quat"][:T, i, k],
        )
        if name in arts:
            a = arts[name]
            o.articulation, o.ref_articulation = x["art_q"][:T, i, a], x["ref_art_q"][:T, i, a]
            o.joint_type, o.part_mesh_path, o.joint = env.scene.objects[name].obj.joint, part_mesh, joint
        objects.append(o)
    return Rollout(
        sequence=env.bank.names[seq],
        embodiment=env.embodiment.name,
        method=method,
        fps=1.0 / env.dt,
        start_frame=0,
        seq_len=int(env.bank.length[seq]),
        terminated=terminated,
        hands=hands,
        objects=objects,
        actions=x["action"][:T, i].astype(np.float32),
        reward=x["reward"][:T, i],
        description=description,
        failure=failure,
    )
