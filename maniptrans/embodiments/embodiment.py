"""The ``Embodiment``: a robot hand plugin loaded from ``conf/embodiment/<name>.yaml`` and its URDFs."""

from __future__ import annotations

import difflib
import functools
import hashlib
from pathlib import Path

import mujoco
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from maniptrans.config import FINGERS, KEYPOINT_NAMES, SIDES, EmbodimentConfig, SideConfig, project_root
from maniptrans.embodiments.kinematics import KinematicTree
from maniptrans.embodiments.urdf_tools import load_urdf
from maniptrans.geometry import axis_rotations_matrix, matrix_to_quat, quat_to_matrix


class EmbodimentError(ValueError):
    """A hand declaration does not match its model (or cannot be read). The message names the YAML file."""


def resolve_asset(path: str, yaml_file: Path | None) -> Path:
    """Find an asset named in an embodiment YAML.

    Relative paths are tried against the project that holds the YAML's config folder
    (``<project>/conf/embodiment/x.yaml``), the YAML's own folder, this project's root and the working
    directory, in that order.

    Raises:
        FileNotFoundError: nowhere to be found; the message lists the places tried.

    """
    p = Path(path).expanduser()
    if p.is_absolute():
        if p.exists():
            return p
        raise FileNotFoundError(f"{p} does not exist")
    bases = []
    if yaml_file is not None:
        bases += [yaml_file.parent.parent.parent, yaml_file.parent]
    bases += [project_root(), Path.cwd()]
    for base in bases:
        if (base / p).exists():
            return (base / p).resolve()
    raise FileNotFoundError(f"{path} not found; looked in: " + ", ".join(str(b) for b in bases))


def mirrored_urdf(path: Path, axis: str) -> Path:
    """The mirror image of URDF ``path`` across ``axis`` (:func:`~maniptrans.embodiments.urdf_tools.
    mirror_urdf_file`), generated once into the cache folder, keyed by the file's bytes and the axis."""
    from maniptrans.data.objects import cache_dir
    from maniptrans.embodiments.urdf_tools import mirror_urdf_file

    digest = hashlib.sha1(path.read_bytes() + axis.encode()).hexdigest()[:16]
    out = cache_dir() / "mirrored_hands" / digest / f"{path.stem}_mirrored_{axis}.urdf"
    if not out.is_file():
        mirror_urdf_file(path, out, axis)
    return out


class Hand:
    """One side of an embodiment: compiled MuJoCo model, joint limits and batched keypoint kinematics.

    Args:
        cfg: the embodiment config.
        side: ``"right"`` or ``"left"``.
        yaml_file: where ``cfg`` came from (for messages and relative paths).

    """

    def __init__(self, cfg: EmbodimentConfig, side: str, yaml_file: Path | None = None):
        self.cfg = cfg
        self.side = side
        self.side_cfg: SideConfig = cfg[side]
        self.prefix = self.side_cfg.prefix
        self.yaml_file = yaml_file
        self.urdf_path = self._urdf_path(cfg, side, yaml_file)
        self.root_body = self.prefix + cfg.root_body
        self.joint_names = [self.prefix + j for j in cfg.joints]

    @staticmethod
    def _urdf_path(cfg: EmbodimentConfig, side: str, yaml_file: Path | None) -> Path:
        side_cfg = cfg[side]
        mirror_of = side_cfg.get("mirror_of", None)
        if (side_cfg.urdf is None) == (mirror_of is None):
            raise EmbodimentError(
                f"{yaml_file}: key '{side}': set exactly one of 'urdf' (a file) and 'mirror_of' (the other side, "
                f"mirrored); got urdf={side_cfg.urdf!r}, mirror_of={mirror_of!r}"
            )
        key = f"{side}.urdf" if mirror_of is None else f"{mirror_of}.urdf"
        if mirror_of is not None and (mirror_of not in SIDES or mirror_of == side or cfg[mirror_of].urdf is None):
            raise EmbodimentError(
                f"{yaml_file}: key '{side}.mirror_of': expected the other side, which must have a 'urdf'; got "
                f"{mirror_of!r}"
            )
        try:
            path = resolve_asset(cfg[mirror_of or side].urdf, yaml_file)
        except FileNotFoundError as e:
            raise EmbodimentError(f"{yaml_file}: key '{key}': {e}") from None
        if mirror_of is None:
            return path
        axis = side_cfg.mirror_axis
        if axis not in ("x", "y", "z"):
            raise EmbodimentError(f"{yaml_file}: key '{side}.mirror_axis': expected x, y or z, got {axis!r}")
        return mirrored_urdf(path, axis)

    def name(self, local: str) -> str:
        """Full body/joint name for a name written without the side prefix (after this side's ``body_map``)."""
        return self.prefix + self.side_cfg.body_map.get(local, local)

    # ------------------------------------------------------------------ MuJoCo
    def spec(self) -> mujoco.MjSpec:
        """A fresh ``MjSpec`` of the hand alone (root fixed to the world; fixed frames kept as bodies)."""
        spec = mujoco.MjSpec.from_file(str(self.urdf_path))
        spec.compiler.fusestatic = False
        spec.compiler.discardvisual = True
        spec.compiler.balanceinertia = True
        spec.meshdir = str(self.urdf_path.parent)
        # URDF <mimic> tags become joint equalities; every declared joint is simulated independently
        # (as in the official code, where Isaac Gym ignores mimic)
        for eq in list(spec.equalities):
            spec.delete(eq)
        return spec

    @functools.cached_property
    def model(self) -> mujoco.MjModel:
        """The compiled hand alone."""
        try:
            return self.spec().compile()
        except Exception as e:  # MuJoCo raises ValueError with the compiler's message
            raise EmbodimentError(
                f"{self.yaml_file}: key '{self.side}.urdf': {self.urdf_path} does not compile in MuJoCo: {e}"
            ) from None

    @functools.cached_property
    def joint_limits(self) -> torch.Tensor:
        """``(n_joints, 2)`` lower/upper limits in the order of ``joint_names`` (rad or m)."""
        m = self.model
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in self.joint_names]
        return torch.as_tensor(m.jnt_range[ids], dtype=torch.float32)

    @property
    def num_joints(self) -> int:
        """Number of actuated joints."""
        return len(self.joint_names)

    @functools.cached_property
    def mass(self) -> float:
        """Total mass in kg."""
        return float(self.model.body_subtreemass[1])

    # ------------------------------------------------------------------ kinematics
    @functools.cached_property
    def tree(self) -> KinematicTree:
        """Torch forward kinematics of the URDF."""
        try:
            return KinematicTree(load_urdf(self.urdf_path), self.joint_names)
        except (KeyError, ValueError) as e:
            raise EmbodimentError(f"{self.yaml_file}: key 'joints': {e} ({self.urdf_path})") from None

    def _offset(self, point) -> list[float]:
        # OmegaConf types the items of dict[str, list[BodyPoint]] but does not fill their defaults
        off = list(point.get("offset", None) or [0.0, 0.0, 0.0])
        if self.side_cfg.mirror_offsets is not None:
            off["xyz".index(self.side_cfg.mirror_offsets)] *= -1.0
        return off

    @functools.cached_property
    def keypoint_points(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Tracked points of the keypoint map: ``(keypoint index (P,), link index (P,), offset (P, 3))``."""
        kp, links, offs = [], [], []
        for k, name in enumerate(KEYPOINT_NAMES):
            for bp in self.cfg.keypoints.get(name, []):
                kp.append(k)
                links.append(self.tree.link_index[self.name(bp.body)])
                offs.append(self._offset(bp))
        return torch.tensor(kp), torch.tensor(links), torch.tensor(offs, dtype=torch.float32).reshape(-1, 3)

    @functools.cached_property
    def keypoint_mask(self) -> torch.Tensor:
        """``(21,)`` bool: which human keypoints have at least one robot body."""
        mask = torch.zeros(len(KEYPOINT_NAMES), dtype=torch.bool)
        mask[self.keypoint_points[0]] = True
        return mask

    @functools.cached_property
    def fingertip_points(self) -> tuple[torch.Tensor, torch.Tensor]:
        """Fingertip points in finger order (thumb..pinky): ``(link index (5,), offset (5, 3))``."""
        links = [self.tree.link_index[self.name(self.cfg.fingertips[f].body)] for f in FINGERS]
        offs = [self._offset(self.cfg.fingertips[f]) for f in FINGERS]
        return torch.tensor(links), torch.tensor(offs, dtype=torch.float32)

    def tracked_points(self, q, root_pos=None, root_quat=None) -> torch.Tensor:
        """World positions ``(B, P, 3)`` of every body point of the keypoint map (m)."""
        _, links, offs = self.keypoint_points
        return self.tree.points(q, links, offs, root_pos, root_quat)

    def keypoints(self, q, root_pos=None, root_quat=None) -> torch.Tensor:
        """Robot keypoints ``(B, 21, 3)`` in the human order (mean of each keypoint's body points).

        Args:
            q: ``(B, n_joints)`` joint positions.
            root_pos: ``(B, 3)`` root body position (m), or None for the origin.
            root_quat: ``(B, 4)`` root orientation (wxyz), or None for identity.

        Returns:
            ``(B, 21, 3)`` positions in metres; keypoints with no robot body (see ``keypoint_mask``) are NaN.

        """
        kp, _, _ = self.keypoint_points
        pts = self.tracked_points(q, root_pos, root_quat)
        out = torch.zeros(q.shape[0], len(KEYPOINT_NAMES), 3, dtype=pts.dtype, device=pts.device)
        out.index_add_(1, kp.to(pts.device), pts)
        count = torch.bincount(kp, minlength=len(KEYPOINT_NAMES)).to(pts)
        return out / count[None, :, None]  # 0/0 -> NaN for unmapped keypoints

    def keypoints_at_wrist(self, q, wrist_pos, wrist_quat) -> torch.Tensor:
        """Robot keypoints ``(B, 21, 3)`` with the root placed by a human wrist pose (``wrist_alignment``).

        Args:
            q: ``(B, n_joints)`` joint positions.
            wrist_pos: ``(B, 3)`` human wrist position (m).
            wrist_quat: ``(B, 4)`` human wrist orientation (wxyz, MANO wrist frame).

        """
        return self.keypoints(q, *self.root_pose_from_wrist(wrist_pos, wrist_quat))

    def fingertips(self, q, root_pos=None, root_quat=None) -> torch.Tensor:
        """Fingertip positions ``(B, 5, 3)`` (thumb, index, middle, ring, pinky), metres."""
        links, offs = self.fingertip_points
        return self.tree.points(q, links, offs, root_pos, root_quat)

    # ------------------------------------------------------------------ wrist alignment
    @functools.cached_property
    def wrist_alignment(self) -> tuple[torch.Tensor, torch.Tensor]:
        """``(R (3, 3), t (3,))``: root rotation = wrist rotation @ R; ``t`` = the wrist in the root frame."""
        R = axis_rotations_matrix([(r.axis, r.deg) for r in self.side_cfg.wrist_rotation])
        return R.float(), torch.tensor(list(self.side_cfg.wrist_translation), dtype=torch.float32)

    def root_pose_from_wrist(self, wrist_pos: torch.Tensor, wrist_quat: torch.Tensor):
        """Robot root pose from the human wrist pose (MANO wrist frame).

        Args:
            wrist_pos: ``(B, 3)`` human wrist position (m).
            wrist_quat: ``(B, 4)`` human wrist orientation (wxyz).

        Returns:
            ``(root_pos (B, 3), root_quat (B, 4))``.

        """
        R, t = self.wrist_alignment
        R_root = quat_to_matrix(wrist_quat) @ R.to(wrist_quat)
        return wrist_pos - R_root @ t.to(wrist_quat), matrix_to_quat(R_root)

    def default_pose(self) -> torch.Tensor:
        """``(n_joints,)`` a mid-range pose clamped to contain zero where zero is within limits."""
        lo, hi = self.joint_limits.unbind(-1)
        return torch.clamp(torch.zeros_like(lo), lo, hi)


#: keys every embodiment YAML must set (the schema's MISSING fields)
REQUIRED_KEYS = ("name", "right", "left", "root_body", "joints", "keypoints", "fingertips", "contact_bodies")


class Embodiment:
    """A robot hand plugin: config plus both sides.

    Args:
        cfg: the embodiment config (a composed Hydra node or a loaded YAML).
        yaml_file: the YAML the config came from, named in every error message.

    """

    def __init__(self, cfg: EmbodimentConfig | DictConfig, yaml_file: Path | str | None = None):
        self.cfg = cfg
        self.yaml_file = Path(yaml_file) if yaml_file is not None else None
        if OmegaConf.is_config(cfg):
            missing = [k for k in REQUIRED_KEYS if OmegaConf.is_missing(cfg, k)]
            if missing:
                raise EmbodimentError(
                    f"{self.yaml_file or '<embodiment config>'}: missing required key(s) {missing}; an embodiment "
                    f"YAML declares {list(REQUIRED_KEYS)} (see README 'Adding a hand')"
                )
        self.name: str = cfg.name

    @functools.cached_property
    def hands(self) -> dict[str, Hand]:
        """Both sides, ``{"right": Hand, "left": Hand}``."""
        return {side: Hand(self.cfg, side, self.yaml_file) for side in SIDES}

    def hand(self, side: str) -> Hand:
        """One side."""
        if side not in SIDES:
            raise ValueError(f"side must be one of {SIDES}, got {side!r}")
        return self.hands[side]

    def validate(self) -> Embodiment:
        """Check every declared name against the compiled models.

        Returns:
            self, for chaining.

        Raises:
            EmbodimentError: one error listing every mismatch, each naming the YAML file, the key and the
                missing body or joint (with the closest existing names).

        """
        problems: list[str] = []
        cfg = self.cfg
        missing_kp = [k for k in KEYPOINT_NAMES if k not in cfg.keypoints]
        unknown_kp = [k for k in cfg.keypoints if k not in KEYPOINT_NAMES]
        if missing_kp:
            problems.append(f"key 'keypoints': missing entries {missing_kp} (list [] for no robot body)")
        for k in unknown_kp:
            problems.append(f"key 'keypoints.{k}': not a keypoint name; expected one of {list(KEYPOINT_NAMES)}")
        for f in FINGERS:
            if f not in cfg.fingertips:
                problems.append(f"key 'fingertips': missing finger '{f}'")
        for gname, g in cfg.reward_groups.items():
            for k in g.keypoints:
                if k not in KEYPOINT_NAMES:
                    problems.append(f"key 'reward_groups.{gname}.keypoints': '{k}' is not a keypoint name")
        if len(cfg.contact_bodies) != len(FINGERS):
            problems.append(
                f"key 'contact_bodies': {len(cfg.contact_bodies)} entries; expected {len(FINGERS)}, one per finger "
                f"{list(FINGERS)} (a hand with fewer fingers repeats a body for the missing ones, e.g. its last "
                "finger's, as for 'fingertips')"
            )
        for side, hand in self.hands.items():
            try:
                m = hand.model
            except EmbodimentError as e:
                problems.append(str(e).split(": ", 1)[1])
                continue
            bodies = [m.body(i).name for i in range(m.nbody)]
            joints = {m.joint(i).name: int(m.jnt_type[i]) for i in range(m.njnt)}

            def need_body(key: str, local: str, hand=hand, bodies=bodies, side=side) -> None:
                if hand.name(local) not in bodies:
                    problems.append(
                        f"key '{key}': body '{hand.name(local)}' ({side}) not in {hand.urdf_path.name}"
                        + _did_you_mean(hand.name(local), bodies)
                    )

            need_body("root_body", cfg.root_body)
            if hand.name(cfg.root_body) in bodies and m.body(hand.name(cfg.root_body)).parentid[0] != 0:
                problems.append(
                    f"key 'root_body': '{hand.name(cfg.root_body)}' is not the root link of {hand.urdf_path.name}"
                )
            for j in cfg.joints:
                if hand.name(j) not in joints:
                    problems.append(
                        f"key 'joints': joint '{hand.name(j)}' ({side}) not in {hand.urdf_path.name}"
                        + _did_you_mean(hand.name(j), list(joints))
                    )
            declared = {hand.name(j) for j in cfg.joints}
            for jn, jt in joints.items():
                if jt in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)) and jn not in declared:
                    problems.append(f"key 'joints': movable joint '{jn}' of {hand.urdf_path.name} is not declared")
            for k, pts in cfg.keypoints.items():
                for i, bp in enumerate(pts):
                    need_body(f"keypoints.{k}[{i}].body", bp.body)
            for f, bp in cfg.fingertips.items():
                need_body(f"fingertips.{f}.body", bp.body)
            for i, b in enumerate(cfg.contact_bodies):
                need_body(f"contact_bodies[{i}]", b)
            if hand.side_cfg.mirror_offsets not in (None, "x", "y", "z"):
                problems.append(
                    f"key '{side}.mirror_offsets': expected x, y, z or null, got '{hand.side_cfg.mirror_offsets}'"
                )
            for i, r in enumerate(hand.side_cfg.wrist_rotation):
                if r.axis not in ("x", "y", "z"):
                    problems.append(f"key '{side}.wrist_rotation[{i}].axis': expected x, y or z, got '{r.axis}'")
        if problems:
            raise EmbodimentError(
                f"{self.yaml_file or '<embodiment config>'}: embodiment '{self.name}' does not "
                "match its model:\n  - " + "\n  - ".join(problems)
            )
        return self

    def describe(self) -> str:
        """A human-readable summary: DoF, joints with limits, keypoint map, fingertips, masses."""
        lines = [f"embodiment: {self.name}" + (f"  ({self.yaml_file})" if self.yaml_file else "")]
        if self.cfg.description:
            lines.append(f"  {self.cfg.description}")
        for side, hand in self.hands.items():
            lim = hand.joint_limits.numpy()
            lines.append(
                f"\n[{side}] urdf={hand.urdf_path.name} root={hand.root_body} dof={hand.num_joints} "
                f"mass={hand.mass:.3f} kg bodies={hand.model.nbody - 1}"
            )
            lines.append(f"  {'joint':<34}{'lower':>9}{'upper':>9}")
            for n, (lo, hi) in zip(hand.joint_names, lim, strict=True):
                lines.append(f"  {n:<34}{lo:>9.4f}{hi:>9.4f}")
            lines.append("  keypoint map:")
            for k in KEYPOINT_NAMES:
                pts = self.cfg.keypoints.get(k, [])
                desc = ", ".join(hand.name(p.body) + _fmt_offset(hand._offset(p)) for p in pts) or "-"
                lines.append(f"    {k:<22}{desc}")
            tips = ", ".join(
                f"{f}={hand.name(self.cfg.fingertips[f].body)}{_fmt_offset(hand._offset(self.cfg.fingertips[f]))}"
                for f in FINGERS
            )
            lines.append(f"  fingertips: {tips}")
            lines.append(f"  contact bodies: {', '.join(hand.name(b) for b in self.cfg.contact_bodies)}")
        return "\n".join(lines)


def _fmt_offset(off) -> str:
    off = np.asarray(list(off), dtype=float)
    return "" if not off.any() else " + [" + ", ".join(f"{v:.4f}" for v in off) + "]"


def _did_you_mean(name: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(name, choices, n=3)
    return f" (did you mean {', '.join(repr(c) for c in close)}?)" if close else ""


def load_embodiment_yaml(path: str | Path, validate: bool = True) -> Embodiment:
    """Load an embodiment YAML directly (outside the Hydra app), typed by the schema.

    Args:
        path: ``conf/embodiment/<name>.yaml`` (its ``defaults`` list is ignored).
        validate: run :meth:`Embodiment.validate`.

    Raises:
        EmbodimentError: unreadable file, unknown key or wrong type (named with the file), or a mismatch.

    """
    path = Path(path)
    try:
        raw = OmegaConf.load(path)
        raw.pop("defaults", None)
        cfg = OmegaConf.merge(OmegaConf.structured(EmbodimentConfig), raw)
    except Exception as e:  # OmegaConf's errors name the key; add the file
        raise EmbodimentError(f"{path}: {e}") from None
    emb = Embodiment(cfg, path)
    return emb.validate() if validate else emb
