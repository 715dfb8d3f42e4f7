"""Structured-config schemas for every config group, registered in Hydra's ConfigStore.

Each YAML in ``conf/<group>/`` starts with ``defaults: [<group>_schema, _self_]`` so that a misspelled key or
a wrong type fails when Hydra composes the config, with Hydra's message naming the key.
"""

from __future__ import annotations

import enum
import os
import socket
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

from maniptrans.envs.config import EnvConfig, TaskConfig

#: The 21 human hand keypoints, in the order used everywhere (REFERENCE.md section 1).
KEYPOINT_NAMES: tuple[str, ...] = (
    "wrist",
    *(
        f"{f}_{j}"
        for f in ("thumb", "index", "middle", "ring", "pinky")
        for j in ("proximal", "intermediate", "distal", "tip")
    ),
)
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "pinky")
#: indices of the fingertip keypoints in :data:`KEYPOINT_NAMES`, thumb..pinky: (4, 8, 12, 16, 20)
TIPS: tuple[int, ...] = tuple(KEYPOINT_NAMES.index(f"{f}_tip") for f in FINGERS)
SIDES: tuple[str, ...] = ("right", "left")


# --------------------------------------------------------------------------------------------- choices
# Each choice is an Enum field: a bad value fails when Hydra composes the config, naming the key and the choices.
# Members compare equal to their strings.
class Integrator(enum.StrEnum):
    """MuJoCo's integrators."""

    euler = "euler"
    rk4 = "rk4"
    implicit = "implicit"
    implicitfast = "implicitfast"


class FrictionCone(enum.StrEnum):
    """MuJoCo's friction cones (elliptic is recommended for grasping)."""

    pyramidal = "pyramidal"
    elliptic = "elliptic"


class Side(enum.StrEnum):
    """A hand."""

    right = "right"
    left = "left"


class Axis(enum.StrEnum):
    """A coordinate axis."""

    x = "x"
    y = "y"
    z = "z"


class ResidualBase(enum.StrEnum):
    """What a residual policy corrects: the imitators (ManipTrans), the retargeted action (Retarget+Residual) or
    nothing (RL-Only)."""

    imitator = "imitator"
    imitator_wrist_pd = "imitator_wrist_pd"  # the imitators plus a wrist pull to the retargeted root (a departure)
    imitator_wrist = "imitator_wrist"  # the imitators' wrist commands, the retargeted joint targets (a departure)
    retarget = "retarget"
    none = "none"


class ImitatorBaseAction(enum.StrEnum):
    """What an imitator's output is added to: nothing (the paper) or the Retarget-Only action (a departure)."""

    none = "none"
    retarget = "retarget"


class KeypointOrder(enum.StrEnum):
    """Orders of 21-keypoint hand tracks: OpenPose (= MediaPipe) or MANO's 16 joints then the 5 tips."""

    openpose = "openpose"
    mediapipe = "mediapipe"
    mano = "mano"


class QuatOrder(enum.StrEnum):
    """Component order of quaternions in a file."""

    wxyz = "wxyz"
    xyzw = "xyzw"


class KeypointView(enum.StrEnum):
    """Where a rollout video draws the reference human keypoints."""

    beside = "beside"
    over = "over"
    none = "none"


class SyntheticKind(enum.StrEnum):
    """What the synthetic generator makes."""

    hand_only = "hand_only"
    hand_object = "hand_object"


def project_root() -> Path:
    """The repository root when running from a checkout (it holds ``conf/``), else the working directory."""
    root = Path(__file__).resolve().parents[1]
    return root if (root / "conf" / "config.yaml").exists() else Path.cwd()


def conf_dir() -> Path:
    """Absolute path of the Hydra config root, so the app works from any working directory."""
    return Path(__file__).resolve().parents[1] / "conf"


def compose_config(overrides: list[str]) -> DictConfig:
    """The app's config for ``overrides``, as ``python -m maniptrans`` composes it, for scripts and tests: the
    schemas registered, the config roots of ``$MANIPTRANS_CONF_DIRS`` (users' own hands) on Hydra's search path."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from maniptrans.embodiments.registry import env_conf_dirs

    register_configs()
    GlobalHydra.instance().clear()
    extra = [f"file://{p.resolve()}" for p in env_conf_dirs()]
    search = [f"hydra.searchpath=[{','.join(extra)}]"] if extra else []
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return compose(config_name="config", overrides=[*search, *overrides])


def import_target(path: str, key: str):
    """The function a config names by its dotted path (``module.function``, as Hydra's ``_target_``), through
    Hydra's own lookup.

    Raises:
        ValueError: the path does not name an importable callable; the message names the config ``key``.
    """
    from hydra.utils import get_method

    try:
        return get_method(str(path))
    except Exception as e:  # noqa: BLE001 - Hydra raises ImportError or ValueError, with its reason in the text
        reason = " ".join(line.strip() for line in str(e).splitlines() if line.strip())
        raise ValueError(f"{key}: cannot import {path!r} ({reason})") from None


# --------------------------------------------------------------------------------------------- embodiment
@dataclass
class BodyPoint:
    """A point fixed to a robot body: the body's frame origin plus a local offset (metres)."""

    body: str = MISSING
    offset: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclass
class AxisRotation:
    """A rotation by ``deg`` degrees about the frame axis ``axis`` (x, y or z)."""

    axis: str = MISSING
    deg: float = MISSING


@dataclass
class SideConfig:
    """One hand side: its URDF, the prefix of its link/joint names, and its alignment to the human wrist.

    The robot root orientation is ``R_human_wrist @ R``, with ``R`` the product of ``wrist_rotation`` in order
    (human wrist in MANO's frame: right hand fingers along -x, palm facing -y); ``wrist_translation`` is where
    the human wrist lies in the robot root frame: the root sits at ``p_wrist - R_root @ wrist_translation``.
    ``body_map`` renames bodies for this side (e.g. a left hand whose finger links are numbered in the other
    order); names not in it are used as written. ``mirror_offsets`` (x, y or z) reflects the local offsets of the
    keypoint map and fingertips across that link-frame axis for this side, for mirrored hands whose offsets are
    declared once for the right side. ``mirror_of`` (e.g. ``right``, with ``urdf`` left out) makes this side the
    mirror image of that side's URDF, reflected across the plane normal to ``mirror_axis`` of its root frame (the
    hand's thumb-to-pinky axis), generated once and cached: a new hand needs only its right URDF.
    """

    urdf: str | None = None
    mirror_of: str | None = None
    mirror_axis: Axis = Axis.y
    prefix: str = ""
    body_map: dict[str, str] = field(default_factory=dict)  # this side's name for a body named in the YAML
    mirror_offsets: str | None = None
    wrist_rotation: list[AxisRotation] = field(default_factory=list)
    wrist_translation: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])


@dataclass
class PDConfig:
    """Joint position-actuator gains.

    ``stiffness``/``damping`` (N m/rad, N m s/rad) apply to every joint when given; when null, each joint
    gets a critically damped loop at ``frequency`` Hz from its effective inertia at the mid pose.
    """

    stiffness: float | None = None
    damping: float | None = None
    frequency: float = 6.0
    damping_ratio: float = 1.0
    armature: float = 1e-4
    joint_damping: float = 0.0


@dataclass
class ActuatorConfig:
    """One drive of the real hand (``actuation.actuators``): the simulated joint it moves and its command units.

    ``command`` is the vendor's command value at the joint's lower and upper limit, mapped linearly between them
    (RH56: ``[1000, 0]``, open at 1000); empty: commands are the joint angle in radians.
    """

    name: str = MISSING
    joint: str = MISSING
    command: list[float] = field(default_factory=list)


@dataclass
class MimicConfig:
    """A joint coupled to a drive: ``q = multiplier * q[joint] + offset`` (URDF ``<mimic>``)."""

    joint: str = MISSING
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass
class ActuationConfig:
    """How the real hand drives its simulated joints (``stage=deploy``).

    ``actuators`` lists the real drives in the vendor's command order; ``mimic`` couples the other joints to them
    (joint name, without the side prefix, -> :class:`MimicConfig`); URDF ``<mimic>`` tags are read too and the YAML
    wins. Empty (the default): every simulated joint is its own drive, in radians.
    """

    actuators: list[ActuatorConfig] = field(default_factory=list)
    mimic: dict[str, MimicConfig] = field(default_factory=dict)
    command_unit: str = "rad"


@dataclass
class RewardGroupConfig:
    """A tracked keypoint group: reward ``weight * exp(-decay * mean distance)`` and termination threshold.

    ``threshold`` (m) is the hand-failure distance at curriculum scale 0.7 (REFERENCE.md section 6).
    """

    keypoints: list[str] = MISSING
    weight: float = MISSING
    decay: float = MISSING
    threshold: float = MISSING


def _default_groups() -> dict[str, RewardGroupConfig]:
    tips = {
        "thumb": (0.9, 100.0, 0.04),
        "index": (0.8, 90.0, 0.045),
        "middle": (0.75, 80.0, 0.05),
        "ring": (0.6, 60.0, 0.06),
        "pinky": (0.6, 60.0, 0.06),
    }
    groups = {f"{f}_tip": RewardGroupConfig([f"{f}_tip"], w, d, t) for f, (w, d, t) in tips.items()}
    groups["level_1"] = RewardGroupConfig([f"{f}_proximal" for f in FINGERS], 0.5, 50.0, 0.07)
    groups["level_2"] = RewardGroupConfig(
        [f"{f}_{j}" for f in FINGERS for j in ("intermediate", "distal")], 0.3, 40.0, 0.08
    )
    return groups


@dataclass
class HandWristConfig:
    """A hand's own wrist gears, as accelerations (used where ``sim.wrist.force_accel``/``torque_accel`` are unset).

    The official gears (``sim.wrist.force_gear``/``torque_gear``: 8.3 N, 0.33 N m) were set for a light hand; the
    wrist damping scales with each hand's mass, so on a heavier hand they cap its speed and turning rate (Shadow,
    1.27 kg: 0.33 m/s at a full command, where the Inspire's 0.19 kg reach 2.2 m/s). Set to about the
    accelerations the Inspire gets from the official gears, they give the hand its agility: force = ``force_accel``
    x hand mass, torque = ``torque_accel`` x mean rotational inertia about the root (at the mid pose).
    """

    force_accel: float | None = None  # m/s^2 per unit command (the Inspire's under the official gears: 43.4)
    torque_accel: float | None = None  # rad/s^2 per unit command (the Inspire's: 235 at its mid pose)


@dataclass
class HandRetargetConfig:
    """A hand's own retargeting settings (``retarget:`` in its YAML; null keeps
    :class:`~maniptrans.retarget.settings.RetargetSettings`' default).

    Human keypoints are joint centres: a pose that fits them can sink a robot finger whose links reach past its
    fingertip point 1-2 cm into the object, and a PD-tracked hand then shoves the object before the grasp and drags
    it off after the human lets go. ``clearance_weight`` > 0 keeps the hand's collision shapes out of the objects
    (``maniptrans.retarget.clearance``; a departure from the paper's keypoint-only fit).
    """

    clearance_weight: float | None = None  # 0: off (the paper)
    clearance_free_depth: float | None = None  # m a collision shape may reach into a resting object (default 2 mm)
    clearance_held_depth: float | None = None  # m it may reach into a held one (the grip; default 15 mm)
    # > 0: pull each coupled joint towards its ratio of its drive (the real hand's <mimic>); 0: off (the paper)
    coupling_weight: float | None = None


@dataclass
class EmbodimentConfig:
    """A robot hand plugin (``conf/embodiment/<name>.yaml``); see README "Adding a hand".

    Body and joint names are written without the side prefix; the loader prepends ``<side>.prefix``.
    """

    name: str = MISSING
    description: str = ""
    right: SideConfig = MISSING
    left: SideConfig = MISSING
    root_body: str = MISSING
    joints: list[str] = MISSING
    pd: PDConfig = field(default_factory=PDConfig)
    keypoints: dict[str, list[BodyPoint]] = MISSING
    fingertips: dict[str, BodyPoint] = MISSING
    contact_bodies: list[str] = MISSING
    reward_groups: dict[str, RewardGroupConfig] = field(default_factory=_default_groups)
    self_collision: bool = False
    actuation: ActuationConfig = field(default_factory=ActuationConfig)
    wrist: HandWristConfig = field(default_factory=HandWristConfig)
    retarget: HandRetargetConfig = field(default_factory=HandRetargetConfig)


# --------------------------------------------------------------------------------------------- sim
@dataclass
class FrictionConfig:
    """Sliding friction per geom class.

    MuJoCo uses the larger of two geoms' values unless priorities differ; the table has priority, so
    object-table uses ``table``. Defaults reproduce PhysX's averaging of the official values (hand 4.0,
    object 2.0, table 0.1): hand-object 3.0, object-table 1.05.
    """

    hand: float = 3.0
    object: float = 2.0
    table: float = 1.05
    # torsional friction (m) of hand geoms, used with ``sim.condim`` >= 4: about mu times the radius of a contact patch
    # (0.05: the hand friction 3 times a 1.7 cm pad)
    hand_torsional: float = 0.05


@dataclass
class WristConfig:
    """The floating wrist: force/torque motors in the world frame (REFERENCE.md section 3)."""

    force_gear: float = 500.0 / 60.0  # N per unit command (official: a * dt * 500)
    torque_gear: float = 20.0 / 60.0  # N m per unit command (official: a * dt * 20)
    # when set, the gears scale with each hand instead: force = accel x hand mass, torque = accel x rotational
    # inertia about the root (m/s^2, rad/s^2), so that one policy setting suits light and heavy hands; unset, a
    # hand's own `wrist` (its embodiment YAML, HandWristConfig) applies, and without one the fixed gears
    force_accel: float | None = None
    torque_accel: float | None = None
    linear_damping: float = 20.0  # 1/s, times the hand mass
    angular_damping: float = 20.0  # 1/s, times the hand's rotational inertia


@dataclass
class ArticulationConfig:
    """The joint of an articulated object (a lid's hinge, a drawer's slide); its limits come from the object."""

    damping: float = 0.02  # N m s/rad (hinge) or N s/m (slide)
    frictionloss: float = 0.01  # dry friction, N m or N: a lid left open stays open


@dataclass
class SimConfig:
    """Physics settings shared by every backend."""

    backend: str = "cpu"
    threads: int = 0  # CPU backend and torch threads (0: config.available_cores(), the process's share of the machine)
    timestep: float = 1.0 / 120.0
    substeps: int = 2
    integrator: Integrator = Integrator.implicitfast
    iterations: int = 20
    cone: FrictionCone = FrictionCone.pyramidal  # friction cone (MuJoCo recommends elliptic for grasping)
    impratio: float = 1.0  # frictional-to-normal constraint impedance ratio (> 1 with elliptic cones: less slip)
    # MuJoCo's post-solver no-slip iterations (0: off, MuJoCo's default). Without them a box squeezed between two
    # hands creeps down 1.8 cm/s at any squeeze (benchmarks/contact_creep.py), and the policy raises the hands after it
    # until the hand termination fires; with 10 the transfer suite's bimanual SR goes 12% -> 50% (README, "Contacts")
    noslip_iterations: int = 10
    # hand contact dimensionality: 3 (sliding friction), 4 (+ torsional: a box held between two palms touches each
    # at about one point, and without torsional friction it pivots about the line joining them; a ball held by a few
    # fingertips spins out of them), 6 (+ rolling). 4 by default: with it, and the tracks' pressed fingertips, the
    # transfer suite's single_sphere_6s succeeds (README, "Contacts")
    condim: int = 4
    # contact softness of hand-object and object-table contacts: solref (time constant s, damping ratio) and
    # solimp (dmin, dmax, width m, midpoint, power); null keeps MuJoCo's defaults ([0.02, 1], [0.9, 0.95, 0.001, ...])
    contact_solref: list[float] | None = None
    contact_solimp: list[float] | None = None
    hand_gravity: bool = False
    hand_table_contact: bool = True
    table_size: list[float] = field(default_factory=lambda: [0.6, 0.8, 0.02])
    max_hull_vertices: int = 64
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    wrist: WristConfig = field(default_factory=WristConfig)
    articulation: ArticulationConfig = field(default_factory=ArticulationConfig)
    wrist_ctrl_limit: float = 3.0  # wrist commands (imitator + residual may sum past 1)


# --------------------------------------------------------------------------------------------- objects
@dataclass
class ObjectsConfig:
    """Object assets (REFERENCE.md sections 3-4): convex decomposition, mass, BPS."""

    max_hulls: int = 32  # CoACD max_convex_hull
    threshold: float = 0.07  # CoACD concavity threshold
    max_hull_vertices: int = 64  # vertices per hull (CoACD decimation; MuJoCo maxhullvert)
    density: float = 200.0  # kg/m^3
    max_mass: float = 0.5  # kg, when the mass comes from the density
    bps_points: int = 128
    bps_radius: float = 0.2  # m
    surface_samples: int = 1000


# --------------------------------------------------------------------------------------------- data
@dataclass
class PreprocessConfig:
    """The preprocessing chain applied to every loaded sequence, in this order."""

    fps: float = 60.0  # resample to this rate (slerp for rotations)
    velocity_window: int = 3  # frames of the centred moving average on finite-difference velocities
    wrist_shift: bool = True  # ManipTrans wrist keypoint: J0 - 0.25 (middle_proximal - J0)
    start_frame: int = 0  # crop: first frame kept (after resampling)
    max_frames: int | None = None  # crop: at most this many frames
    min_frames: int = 30  # drop sequences shorter than this (after cropping)
    mirror: bool = False  # also emit the mirrored sequence (right <-> left)
    keypoint_noise: float = 0.0  # sigma (m) of Gaussian noise on hand keypoints (robustness study)
    noise_seed: int = 0
    tip_distances: bool = True  # fingertip-to-object-surface distances per frame (needs the object meshes)
    # press fingertip keypoints in contact onto the object (a departure from the paper, off by default): capture
    # keypoints are joint centres 4-10 mm off the skin, so a hand that tracks them never squeezes. A tip closer
    # than ``press_range`` (m) moves towards the surface point nearest to it, fully at ``press_full`` (m) and
    # closer, to ``press_depth`` (m) inside the surface; 0 turns it off
    press_depth: float = 0.0
    press_range: float = 0.02
    press_full: float = 0.012
    # press only while the nearest object is off the table (from press_lead s before its lift to 0.1 s after it is
    # put down; preprocess.held_weight), so that the hand lets go of an object once it is placed
    press_while_held: bool = False
    press_lead: float = 0.25
    # shift each hand in contact (same range and ramp) this far (m) towards the object's centre, rigidly, so that
    # the wrist controller squeezes (preprocess.squeeze_hands; a departure from the paper, off by default)
    squeeze_depth: float = 0.0


@dataclass
class DataConfig:
    """Fields every data source has (``conf/data/<name>.yaml``)."""

    name: str = MISSING  # the source's name: npz, keypoints, tracks, oakink2, grab, arctic, synthetic, ...
    # the loader, ``module.function`` with the signature (cfg) -> list[Sequence] at the source's native rate; a new
    # source is its YAML in conf/data/ (defaults: [data_schema, _self_], name, this key, its own keys) and that
    # function, anywhere on the Python path
    loader: str = MISSING
    path: str | None = None  # file or folder of the source
    sequences: list[str] = field(default_factory=list)  # names or glob patterns within ``path``; empty = all
    preprocess: PreprocessConfig = field(default_factory=PreprocessConfig)
    # settings of a source that has no schema of its own (free keys, read by its loader)
    options: dict[str, Any] = field(default_factory=dict)


@dataclass
class NpzDataConfig(DataConfig):
    """Sequences in the project's own ``.npz`` format (a file or a folder of them)."""

    name: str = "npz"
    loader: str = "maniptrans.data.loaders.npz.load_npz"


@dataclass
class KeypointsDataConfig(DataConfig):
    """21-keypoint hand tracks from ``.npy``/``.pkl``/``.npz`` files (no objects)."""

    name: str = "keypoints"
    loader: str = "maniptrans.data.loaders.keypoints.load_keypoints"
    order: KeypointOrder = KeypointOrder.openpose  # mediapipe: the same order; mano: 16 MANO joints + 5 tips
    fps: float = 30.0  # native rate (the files carry none)
    side: Side = Side.right
    scale: float = 1.0  # multiply coordinates to get metres
    key: str | None = None  # array key inside .npz/.pkl dicts (default: the only array, or 'joints')
    wrist_height: float = 0.15  # place tracks without global motion this high above the table (m)


@dataclass
class TracksDataConfig(DataConfig):
    """Hand joint tracks plus object poses and meshes, without MANO (``maniptrans.data.loaders.tracks``)."""

    name: str = "tracks"
    loader: str = "maniptrans.data.loaders.tracks.load_tracks"
    order: KeypointOrder = KeypointOrder.openpose  # mediapipe: the same order; mano: 16 MANO joints + 5 tips
    fps: float = 30.0  # native rate, unless the file has an 'fps' key
    up_axis: str = "z"  # the dataset's up axis: z, -z, y, -y, x, -x
    unit_scale: float = 1.0  # multiply keypoints and translations to get metres (0.001 for mm)
    mesh_scale: float | None = None  # multiply mesh vertices to get metres (default: unit_scale)
    quat_order: QuatOrder = QuatOrder.wxyz  # component order of (T, 7) object poses
    max_gap: int = 5  # invalid frames inside a clip: interpolate gaps up to this long, refuse longer ones


@dataclass
class MANODataConfig(DataConfig):
    """Datasets that store MANO / SMPL-X parameters; the licensed model files are the user's."""

    mano_model_dir: str | None = None  # folder with MANO_RIGHT.pkl / MANO_LEFT.pkl (original or cleaned)
    smplx_model_dir: str | None = None  # folder with SMPLX_NEUTRAL.npz etc. (OakInk-V2 SMPL-X route)
    object_mesh_dir: str | None = None  # where object meshes live, when not inside ``path``


@dataclass
class OakInk2DataConfig(MANODataConfig):
    """OakInk-V2 (``anno_preview/*.pkl``, ``object_preview``, ``program``), 120 Hz."""

    name: str = "oakink2"
    loader: str = "maniptrans.data.loaders.oakink2.load_oakink2"
    use_smplx: bool = False  # SMPL-X hands (as ManipTrans) instead of the MANO fits


@dataclass
class GrabDataConfig(MANODataConfig):
    """GRAB (``grab/s<k>/<object>_<intent>_<n>.npz``), 120 Hz."""

    name: str = "grab"
    loader: str = "maniptrans.data.loaders.grab.load_grab"


@dataclass
class ArcticDataConfig(MANODataConfig):
    """ARCTIC (``raw_seqs/s<k>/<obj>_<action>.{mano,object}.npy``), articulated objects."""

    name: str = "arctic"
    loader: str = "maniptrans.data.loaders.arctic.load_arctic"
    fps: float = 30.0


@dataclass
class SyntheticDataConfig(DataConfig):
    """Deterministic synthetic data from a seed (``maniptrans.data.synthetic``)."""

    name: str = "synthetic"
    loader: str = "maniptrans.data.synthetic.generate"
    kind: SyntheticKind = SyntheticKind.hand_object
    num_sequences: int = 4
    seconds: float = 2.0
    seed: int = 0
    sides: list[str] = field(default_factory=lambda: ["right"])  # hand_only: which sides
    # hand_object task mix: single (one hand, one object), bimanual_lift (two hands, one large object),
    # bimanual_two (two hands, one object each), handover; articulated: box_lid_open (one hand holds a box, the
    # other opens its lid), laptop_open (one hand opens a laptop), bottle_cap (one hand holds a bottle, the other
    # twists its cap)
    tasks: list[str] = field(default_factory=lambda: ["single"])
    shapes: list[str] = field(default_factory=lambda: ["box", "cylinder", "sphere"])


# --------------------------------------------------------------------------------------------- environment
# EnvConfig and TaskConfig live beside their code, in maniptrans/envs/config.py


# --------------------------------------------------------------------------------------------- training
@dataclass
class StageConfig:
    """Fields every stage has."""

    name: str = MISSING
    # the stage's function, ``module.function`` with the signature (cfg, run_dir) -> result dict; a stage is its
    # YAML in conf/stage/ (this key plus its own keys) and that function, anywhere on the Python path
    run: str | None = None


@dataclass
class NetworkConfig:
    """Actor/critic sizes: encoder (SiLU) then trunk (ELU); the paper's: encoder 3 x 512 -> 256, trunk 512, 128,
    64 after it (about 1M parameters)."""

    encoder: list[int] = field(default_factory=lambda: [512, 512, 512, 256])
    trunk: list[int] = field(default_factory=lambda: [512, 128, 64])
    log_std_init: float = 0.0
    wrist_log_std_init: float | None = None  # separate initial log-std of the 6 wrist commands per hand
    residual_log_std_init: float = -1.0  # the residual policy's initial log-std (the paper's -1)
    # residual networks: clamp the base action to the env's action bounds before adding the correction, so that the
    # correction acts on joints the imitator drives past their limits (a departure from the paper, off: no gain
    # measured on the suite's single-hand clips, README "Measured departures")
    clamp_base: bool = False


@dataclass
class AlgoConfig:
    """PPO (REFERENCE.md section 7). ``loss`` and ``advantage`` are instantiated with Hydra (TorchRL classes);
    the networks are injected at run time."""

    name: str = "ppo"
    horizon: int = 32  # frames per env per iteration
    minibatch_size: int = 1024
    epochs: int = 5
    lr: float = 5e-4
    kl_target: float = 0.008
    lr_factor: float = 1.5
    lr_min: float = 1e-6
    lr_max: float = 1e-2
    warmup_epochs: int = 0  # linear learning-rate warm-up (iterations); the residual stage uses 10
    warmup_lr_start: float = 1e-6
    max_grad_norm: float = 1.0
    # torch's fused Adam: one kernel for every parameter's update; on 2 CPU cores it halves the optimiser step of the
    # ppo_cpu networks (1.5 -> 0.7 ms per minibatch, about 13% -> 6% of a minibatch step)
    fused_adam: bool = True
    # the update's backbone matmuls: float32, bfloat16 (torch.autocast; heads, weights and loss stay float32) or auto
    # (bfloat16 on a CPU where it is >= 1.5x faster, measured once: maniptrans/rl/precision.py)
    update_precision: str = "auto"
    # the collector's policy forward: auto (the update's precision, so that the behaviour log-probabilities come from
    # the network the update recomputes them with), float32 or bfloat16; evaluation always runs in float32
    collect_precision: str = "auto"
    bounds_loss_coeff: float = 1e-4
    early_stop_slope: float | None = 1e-4  # stop when the reward's slope over 8, 32 and 64 iterations is below
    network: NetworkConfig = field(default_factory=NetworkConfig)
    loss: Any = field(
        default_factory=lambda: {
            "_target_": "torchrl.objectives.ClipPPOLoss",
            "_partial_": True,
            "clip_epsilon": 0.2,
            "entropy_bonus": False,
            "critic_coeff": 2.0,
            "loss_critic_type": "l2",
            "clip_value": True,
            "normalize_advantage": True,
            # the critic's explained variance is a diagnostic the project does not log: two reductions per
            # minibatch saved
            "log_explained_variance": False,
        }
    )
    advantage: Any = field(
        default_factory=lambda: {
            "_target_": "torchrl.objectives.value.GAE",
            "_partial_": True,
            "gamma": 0.99,
            "lmbda": 0.95,
            "average_gae": False,
        }
    )


@dataclass
class CollectorConfig:
    """A TorchRL collector, instantiated with Hydra (env, policy and frames per batch injected)."""

    collector: Any = field(
        default_factory=lambda: {
            "_target_": "torchrl.collectors.Collector",
            "_partial_": True,
            "auto_register_policy_transforms": False,
        }
    )
    # collect the next batch in a background thread while PPO updates on this one (a policy lag of one batch;
    # maniptrans/rl/overlap.py); give the physics and the update one thread each (sim.threads)
    overlap: bool = False
    # torch's intra-op threads while collecting (the env's and the policy's small tensors; the update keeps all of
    # them): 1 left the physics thread pool the cores and trained 22-27% more frames/s on 2 cores (README,
    # "Throughput"); null leaves torch's setting (sim.threads or all cores) for both; ignored with overlap
    torch_threads: int | None = 1


@dataclass
class LoggerConfig:
    """TensorBoard logging and the progress bar."""

    log_every: int = 1  # iterations
    progress: bool = True


@dataclass
class ImitatorCheckpoints:
    """Frozen imitator checkpoints per side for the residual stage."""

    right: str | None = None
    left: str | None = None


@dataclass
class TrainStageConfig(StageConfig):
    """Common to the training stages."""

    total_frames: int = 200_000
    checkpoint_every: int = 20  # iterations
    # continue a run in place: a run directory, or ``last`` (the newest run of this stage and hand under outputs/);
    # frames, optimiser, curriculum, RNG and TensorBoard step carry on from its latest readable checkpoint, and a
    # config that differs in anything but stage.total_frames is refused (see maniptrans/resume.py)
    resume: str | None = None
    checkpoint_dir: str = "checkpoints"  # relative to the run directory, or absolute
    env: EnvConfig = field(default_factory=EnvConfig)
    eval_initial: bool = True  # also evaluate the initial policy (result.json: eval_initial)
    # stop when the reward flattens (algo.early_stop_slope) and no periodic evaluation improved for as long (64
    # iterations); the imitator stage: off
    early_stop: bool = True
    eval_every: int | None = None  # iterations between deterministic evaluations (None: only initial and final)
    stop_on_success: bool = False  # end training at the first periodic evaluation where every rollout succeeds
    # the run's policy (result.json "checkpoint", what stage=transfer scores and exports) is the best one a periodic
    # evaluation saw (most rollouts completed, then most frames survived, then the lowest object or fingertip
    # error), kept as checkpoints/best.pt, when the final policy is worse; false: always the final policy
    keep_best: bool = True
    # fail the run when more than this share of env steps diverged (reset and counted each time), checked from the
    # fifth batch on: a few diverging envs are physics; a steady share is a broken input, model or setting
    max_diverged_share: float = 0.02


@dataclass
class ImitatorStageConfig(TrainStageConfig):
    """``stage=imitator``: train one imitator for ``side`` on hand-only data (mirrored data feed both sides)."""

    name: str = "imitator"
    side: Side = Side.right
    # fine-tune: start from the actor (network, observation normaliser, log-std) of this imitator checkpoint, e.g.
    # the bundled embodiments/<hand>/imitator_<side>.pt; the critic and the optimiser start fresh. None: from scratch
    init_from: str | None = None
    # what the imitator's output is added to: none (the paper: the imitator's action alone) or retarget (the
    # Retarget-Only action: the retargeted joint angles and a PD pull of the wrist to the retargeted root, read from
    # the env's retarget_action observation, which the task imitator_retarget adds; the imitator starts as
    # Retarget-Only and learns a bounded correction of it, a departure)
    base: ImitatorBaseAction = ImitatorBaseAction.none


@dataclass
class ResidualStageConfig(TrainStageConfig):
    """``stage=residual``: train a residual policy on top of frozen imitators, per sequence."""

    name: str = "residual"
    imitator_ckpt: ImitatorCheckpoints = field(default_factory=ImitatorCheckpoints)
    sequence: str | None = None  # name of the sequence in ``data`` to train on (default: the first with objects)
    warmup_epochs: int = 10  # linear learning-rate warm-up from 1e-6 (iterations)
    # what the residual corrects: imitator (ManipTrans), imitator_wrist_pd (the imitators plus a pull of the wrists
    # towards the retargeted root: a departure, no gain measured), imitator_wrist (the imitators' wrist commands and
    # the retargeted joint targets: a departure, README "Measured departures"), retarget (the
    # Retarget+Residual baseline: the retargeted action, observed through env task residual_retarget) or none (the
    # RL-Only baseline: no imitator)
    base: ResidualBase = ResidualBase.imitator
    # stage=transfer: what to write after training (maniptrans.export.report): table, export, video, plots
    outputs: list[str] = field(default_factory=list)


@dataclass
class TransferStageConfig(ResidualStageConfig):
    """``stage=transfer``: the main job. With ``stage.sequence`` it transfers one sequence into the run directory;
    in dataset mode (``stage.output_dir`` set, or ``stage.num_shards`` > 1) it transfers every sequence with objects
    of ``data`` (filter them with ``data.sequences``) in shard ``stage.shard`` of ``stage.num_shards``, each into
    ``<output_dir>/<sequence>/`` with an atomic status record; a rerun skips the ``done`` ones and resumes the
    others from their last checkpoint (``maniptrans/dataset_transfer``)."""

    name: str = "transfer"
    num_shards: int = 1  # the sequence set is split into this many deterministic shards (round robin by name)
    shard: int = 0  # which shard this job transfers (0 .. num_shards - 1); sweep it: 'stage.shard=range(8)'
    # the folder every shard of a dataset transfer writes under (relative paths: to the working directory); null
    # with num_shards > 1: outputs/transfers/<data.name>_<embodiment.name>
    output_dir: str | None = None
    # how many times a sequence that failed (an error, not a policy that missed) is retried by later runs
    max_attempts: int = 3


@dataclass
class CollectStageConfig(StageConfig):
    """``stage=collect``: merge a dataset transfer's sequence folders into one DexManipNet dataset, a leaderboard, a
    summary and plots; it works while shards still run and says what is missing (``maniptrans/dataset_transfer``)."""

    name: str = "collect"
    output_dir: str = MISSING  # the dataset transfer's stage.output_dir
    # seconds between refreshes of the progress counts (done / failed / running / pending, ETA) until nothing is
    # left to run; null: collect once
    watch: float | None = None


# --------------------------------------------------------------------------------------------- stages
@dataclass
class InfoStageConfig(StageConfig):
    """``stage=info``: print the embodiment."""

    name: str = "info"
    sides: list[str] = field(default_factory=lambda: list(SIDES))


@dataclass
class ObjectConfig:
    """A rigid object: a mesh file, or a primitive ``box``/``cylinder``/``sphere`` with ``size``.

    Sizes in metres: box full extents, cylinder ``[radius, height]``, sphere ``[radius]``).
    """

    mesh: str = "box"
    size: list[float] = field(default_factory=lambda: [0.06, 0.06, 0.10])
    pos: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.05])
    mass: float | None = None


@dataclass
class ViewStageConfig(StageConfig):
    """``stage=view``: render the scene offscreen to a PNG."""

    name: str = "view"
    sides: list[str] = field(default_factory=lambda: list(SIDES))
    objects: list[ObjectConfig] = field(default_factory=lambda: [ObjectConfig()])
    width: int = 640
    height: int = 480
    output: str = "scene.png"


@dataclass
class DataStageConfig(StageConfig):
    """``stage=data``: load, preprocess and write sequences as ``.npz``, print a summary table."""

    name: str = "data"
    output_dir: str = "sequences"  # relative to the run directory, or absolute


@dataclass
class EvaluateStageConfig(StageConfig):
    """``stage=evaluate``: deterministic rollouts of each method, scored and tabulated like the paper's Table 1."""

    name: str = "evaluate"
    methods: list[str] = field(default_factory=lambda: ["retarget_only"])  # built-in methods (eval/evaluate.py)
    # trained residual checkpoints: a list of .pt files / run dirs / sweep dirs / globs (row names from each
    # checkpoint's meta), or {row name: [paths]}
    checkpoints: Any = field(default_factory=list)
    sequences: list[str] = field(default_factory=list)  # names in ``data`` for the built-in methods; empty = all
    hand_only: bool = False  # with no names given, also evaluate the sequences without objects
    noise_sigma: float = 0.0  # m: Gaussian noise on the reference hand keypoints (robustness study)
    noise_seed: int = 0
    score_clean: bool = True  # with noise, measure the errors against the clean reference
    max_frames: int | None = None  # at most this many frames per rollout
    env: EnvConfig = field(default_factory=lambda: EnvConfig(task="residual", training=False))


@dataclass
class ExportStageConfig(StageConfig):
    """``stage=export``: roll out a policy on sequences and write a DexManipNet dataset (``maniptrans.export``)."""

    name: str = "export"
    method: str = "retarget_only"  # a built-in method (eval/evaluate.py BASELINES); ignored with ``checkpoint``
    # a trained residual checkpoint: a .pt file, a run dir (its result.json names the checkpoint), a sweep dir or a
    # glob; each is rolled out on the sequence it was trained on, with the settings it was trained with
    checkpoint: str | None = None
    sequences: list[str] = field(default_factory=list)  # names in ``data`` for ``method``; empty = all with objects
    hand_only: bool = False  # with no names given, also export the sequences without objects
    max_frames: int | None = None  # at most this many frames per rollout
    filter_alpha: float | None = 0.4  # first-order low-pass filter of the published arrays; null = off
    output_dir: str = "dexmanipnet"  # relative to the run directory, or absolute (rerun into it to resume)
    overwrite: bool = False  # rewrite sequences the output's manifest lists as complete
    env: EnvConfig = field(default_factory=lambda: EnvConfig(task="residual", training=False))


@dataclass
class RenderStageConfig(StageConfig):
    """``stage=render``: a rollout of a built-in method on one sequence of ``data`` to an MP4 and a tracking-error
    plot (``maniptrans.export.video``, ``maniptrans.export.plots``); with ``run_dir``, that training run's
    TensorBoard curves to a PNG."""

    name: str = "render"
    rollout: bool = True  # False: only the training curves of ``run_dir``
    method: str = "retarget_only"  # a built-in method (eval/evaluate.py BASELINES)
    sequence: str | None = None  # name in ``data``; default: the first with objects, else the first
    max_frames: int | None = None  # at most this many frames
    # terminations held off (check_after large) so the video shows the whole clip; null: end at the first one
    env: EnvConfig = field(default_factory=lambda: EnvConfig(num_envs=1, training=False, check_after=1_000_000))
    width: int = 640  # pixels (even)
    height: int = 480
    fps: float | None = None  # playback rate; default the control rate (real time)
    camera: str = "auto"  # auto (frames everything) | a scene camera (overview) | a camera id
    keypoints: KeypointView = KeypointView.beside  # reference human keypoints
    keypoint_offset: float = 0.15  # m, sideways in the image, for ``beside``
    ghost: bool = True  # translucent object at its reference pose
    overlay: bool = True  # text: sequence, method, frame, errors so far
    video: str = "rollout.mp4"  # output names, in the run directory
    errors_plot: str = "tracking_errors.png"
    run_dir: str | None = None  # a training run directory (its tensorboard/) to plot
    tags: list[str] | None = None  # TensorBoard tags or patterns (train/*); default all
    curves_plot: str = "training_curves.png"


@dataclass
class ArmSideConfig:
    """Where one arm stands and how its hand is mounted (``stage=deploy``).

    ``base_pos`` (m, world; the table top is z = 0) and ``base_yaw`` (deg about z): null chooses them by a small
    search for the placement that reaches the most of the rollout. ``mount_pos`` (m) and ``mount_rotation`` place
    the hand's root in the flange frame; a null rotation points the hand's fingers along the flange's z axis.
    """

    base_pos: list[float] | None = None
    base_yaw: float | None = None
    mount_pos: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    mount_rotation: list[AxisRotation] | None = None


@dataclass
class DeployStageConfig(StageConfig):
    """Real-robot commands from exported rollouts: the hand's drives fitted, arm trajectories by IK, replayed."""

    rollouts: str = MISSING  # a DexManipNet root, a sequence folder or a rollouts.hdf5
    sequence: str | None = None  # with a root: one sequence (folder name or id); null: every complete one
    which: str = "successful"  # successful | failed | all
    max_rollouts: int = 1  # per sequence, in stored order
    arm: str = "fr3"  # conf/arm/<name>.yaml
    rate: float = 50.0  # Hz, the controller rate of the commands and of the replay
    right: ArmSideConfig = field(default_factory=ArmSideConfig)
    left: ArmSideConfig = field(default_factory=ArmSideConfig)
    fit_smoothness: float = 0.1  # weight of the drives' frame-to-frame change in the hand fit
    fit_iterations: int = 300
    ik_tolerance: list[float] = field(default_factory=lambda: [0.005, 2.0])  # m, deg: a reachable tick
    collision_margin: float = 0.01  # m between the arms and from the table
    # replay: the arm joints' servo bandwidth (Hz, critically damped from each joint's inertia)
    arm_frequency: float = 8.0
    # replay: the arm also pushes with the contact wrench the trained (floating, force-driven) wrist pushed with,
    # as joint feed-forward torques (from a re-simulation of the rollout from its actions)
    wrench_feedforward: bool = True
    video: bool = True
    output_dir: str | None = None  # default: <run dir>/deploy


@dataclass
class AppConfig:
    """The top-level config (``conf/config.yaml``)."""

    embodiment: EmbodimentConfig = MISSING
    sim: SimConfig = MISSING
    data: Any = MISSING
    objects: ObjectsConfig = field(default_factory=ObjectsConfig)
    algo: AlgoConfig = MISSING
    collector: CollectorConfig = MISSING
    logger: LoggerConfig = MISSING
    stage: Any = MISSING
    seed: int = 0


DATA_SCHEMAS = {
    "npz": NpzDataConfig,
    "keypoints": KeypointsDataConfig,
    "tracks": TracksDataConfig,
    "oakink2": OakInk2DataConfig,
    "grab": GrabDataConfig,
    "arctic": ArcticDataConfig,
    "synthetic": SyntheticDataConfig,
}


def register_configs() -> None:
    """Register every schema in Hydra's ConfigStore (idempotent)."""
    cs = ConfigStore.instance()
    cs.store(name="maniptrans_schema", node=AppConfig)
    cs.store(group="embodiment", name="embodiment_schema", node=EmbodimentConfig)
    cs.store(group="sim", name="sim_schema", node=SimConfig)
    cs.store(group="stage", name="info_schema", node=InfoStageConfig)
    cs.store(group="stage", name="view_schema", node=ViewStageConfig)
    cs.store(group="stage", name="data_schema", node=DataStageConfig)
    cs.store(group="stage", name="imitator_schema", node=ImitatorStageConfig)
    cs.store(group="stage", name="residual_schema", node=ResidualStageConfig)
    cs.store(group="stage", name="transfer_schema", node=TransferStageConfig)
    cs.store(group="stage", name="collect_schema", node=CollectStageConfig)
    cs.store(group="stage", name="render_schema", node=RenderStageConfig)
    cs.store(group="stage", name="export_schema", node=ExportStageConfig)
    cs.store(group="stage", name="evaluate_schema", node=EvaluateStageConfig)
    cs.store(group="stage", name="deploy_schema", node=DeployStageConfig)
    cs.store(group="algo", name="algo_schema", node=AlgoConfig)
    cs.store(group="collector", name="collector_schema", node=CollectorConfig)
    cs.store(group="logger", name="logger_schema", node=LoggerConfig)
    cs.store(group="task", name="task_schema", node=TaskConfig)
    cs.store(group="data", name="data_schema", node=DataConfig)  # what a new source's YAML builds on
    for name, node in DATA_SCHEMAS.items():
        cs.store(group="data", name=f"{name}_schema", node=node)
    if not OmegaConf.has_resolver("maniptrans_root"):
        OmegaConf.register_new_resolver("maniptrans_root", lambda: str(project_root()))
    if not OmegaConf.has_resolver("output_root"):
        OmegaConf.register_new_resolver("output_root", lambda: str(output_root()))
    if not OmegaConf.has_resolver("run_id"):
        OmegaConf.register_new_resolver("run_id", run_id)


def output_root(cwd: Path | None = None) -> Path:
    """Where runs go: ``./outputs`` of the working directory, as Hydra does by default; the checkout's own
    ``outputs/`` when working inside the checkout (any sub-folder of it)."""
    cwd = (cwd or Path.cwd()).resolve()
    root = project_root().resolve()
    return root / "outputs" if cwd == root or root in cwd.parents else cwd / "outputs"


def available_cores() -> int:
    """The cores this process may use: its CPU affinity (a SLURM or container cpuset), capped by
    ``OMP_NUM_THREADS`` when set (joblib, Ray and submitit workers set it to their share of the machine)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS, Windows
        cores = os.cpu_count() or 1
    omp = os.environ.get("OMP_NUM_THREADS", "")
    return max(1, min(cores, int(omp))) if omp.isdigit() and int(omp) > 0 else cores


def run_id() -> str:
    """A suffix that keeps run folders apart when two runs start in the same second: the host and process id."""
    return f"{socket.gethostname().split('.')[0]}-{os.getpid()}"
