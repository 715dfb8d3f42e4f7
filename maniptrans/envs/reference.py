"""Reference trajectories of many sequences, padded and stacked for vectorised lookup by (sequence, frame)."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import torch

from maniptrans.data.schema import Sequence
from maniptrans.embodiments import Hand
from maniptrans.envs.state import TERM_DTYPE


@dataclass
class HandInit:
    """Robot states per reference frame used to initialise episodes (from retargeting).

    Attributes:
        root_pos: ``(T, 3)`` robot root position (m).
        root_quat: ``(T, 4)`` robot root orientation (wxyz).
        q: ``(T, n_joints)`` joint positions.
    """

    root_pos: torch.Tensor
    root_quat: torch.Tensor
    q: torch.Tensor


def aligned_init(hand: Hand, seq: Sequence, side: str) -> HandInit:
    """Initial states without retargeting: the root placed by the wrist alignment, joints at the default pose."""
    h = seq.hands[side]
    pos, quat = hand.root_pose_from_wrist(h.wrist_pos, h.wrist_quat)
    return HandInit(pos, quat, hand.default_pose().expand(seq.num_frames, -1).clone())


class PackedRows(Mapping):
    """Named views ``{field: (N, ...)}`` of packed reference rows ``(N, D)`` (:meth:`ReferenceBank.unpack`), made
    when first read: a step's terms read about half the fields, and each view is two small ops.

    Args:
        rows: ``(N, D)`` packed rows.
        layout: ``{field: (first column, end column, shape of one row's value)}``.
    """

    __slots__ = ("_rows", "_layout", "_views")

    def __init__(self, rows: torch.Tensor, layout: dict[str, tuple[int, int, tuple[int, ...]]]):
        self._rows, self._layout, self._views = rows, layout, {}

    def __getitem__(self, key: str) -> torch.Tensor:
        view = self._views.get(key)
        if view is None:
            a, b, shape = self._layout[key]
            view = self._views[key] = self._rows[:, a:b].view(self._rows.shape[0], *shape)
        return view

    def __iter__(self) -> Iterator[str]:
        return iter(self._layout)

    def __len__(self) -> int:
        return len(self._layout)

    def __contains__(self, key: object) -> bool:
        return key in self._layout


#: per-frame fields of the packed table: what the tracking terms read (``root_*``: the robot-root targets) and what a
#: reset starts from (``init_root_*`` and ``q``: the retargeted robot state)
FRAME_FIELDS = (
    "init_root_pos",
    "init_root_quat",
    "root_pos",
    "root_quat",
    "wrist_lin_vel",
    "wrist_ang_vel",
    "points",
    "points_vel",
    "tips",
    "tip_dist",
    "q",
)
OBJECT_FIELDS = ("obj_pos", "obj_quat", "obj_lin_vel", "obj_ang_vel")
#: per articulated object (A of them): its joint value (rad or m) and velocity
ARTICULATION_FIELDS = ("art_q", "art_dq")
#: with a look-ahead of k frames: the robot-root target, the reference fingertip-object distances and the retargeted
#: joints of frame t + k (clamped to the last frame), packed beside frame t's
LOOKAHEAD_FIELDS = {"ahead_root_pos": "root_pos", "ahead_tip_dist": "tip_dist", "ahead_q": "init_q"}
_TABLE_SOURCE = {"q": "init_q"}


def _pad(x: torch.Tensor, T: int) -> torch.Tensor:
    """Pad frames (dim 0) to ``T`` by repeating the last frame."""
    if x.shape[0] >= T:
        return x[:T]
    return torch.cat([x, x[-1:].expand(T - x.shape[0], *x.shape[1:])])


class ReferenceBank:
    """References of ``S`` sequences for ``H`` hands (``sides``) and ``K`` objects, as ``(S, T_max, ...)`` tensors.

    Args:
        sequences: preprocessed sequences; all must have every side in ``sides`` and the same object names.
        sides: hands simulated, e.g. ``["right"]`` or ``["right", "left"]``.
        hands: the embodiment's :class:`Hand` per side (for the keypoint map of the tracked points).
        inits: per sequence, ``{side: HandInit}`` (retargeted states); None uses :func:`aligned_init`.
        device: where the tensors live.
        lookahead: ``k`` > 0 packs :data:`LOOKAHEAD_FIELDS` too: each frame's row also holds frame ``t + k``'s
            values (the last frame's past the end).

    Raises:
        ValueError: a sequence lacks a side, or the sequences' objects differ.
    """

    def __init__(
        self,
        sequences: list[Sequence],
        sides: list[str],
        hands: dict[str, Hand],
        inits: list[dict[str, HandInit]] | None = None,
        device: torch.device | str = "cpu",
        lookahead: int = 0,
    ):
        if not sequences:
            raise ValueError("at least one sequence is needed")
        objects = sequences[0].object_names
        for seq in sequences:
            missing = [s for s in sides if s not in seq.sides]
            if missing:
                raise ValueError(f"sequence '{seq.name}' has no {missing} hand (it has {seq.sides})")
            if seq.object_names != objects:
                raise ValueError(
                    f"sequences in one environment must share their objects: '{seq.name}' has "
                    f"{seq.object_names}, '{sequences[0].name}' has {objects}"
                )
        if lookahead < 0:
            raise ValueError(f"lookahead (env.lookahead_frames): expected a number of frames >= 0, got {lookahead}")
        self.lookahead = int(lookahead)
        self.sides, self.object_names = list(sides), list(objects)
        self.names = [s.name for s in sequences]
        self.length = torch.tensor([s.num_frames for s in sequences], device=device)
        self.fps = sequences[0].fps
        T = int(self.length.max())
        inits = inits or [{side: aligned_init(hands[side], s, side) for side in sides} for s in sequences]

        def stack(get) -> torch.Tensor:
            return torch.stack(
                [torch.stack([_pad(get(seq, i, side), T) for side in sides], 1) for i, seq in enumerate(sequences)]
            ).to(device)

        kp_index = {side: hands[side].keypoint_points[0] for side in sides}
        self.wrist_pos = stack(lambda s, i, side: s.hands[side].wrist_pos)  # (S, T, H, 3)
        self.wrist_quat = stack(lambda s, i, side: s.hands[side].wrist_quat)
        self.wrist_lin_vel = stack(lambda s, i, side: s.hands[side].wrist_lin_vel)
        self.wrist_ang_vel = stack(lambda s, i, side: s.hands[side].wrist_ang_vel)
        self.joints = stack(lambda s, i, side: s.hands[side].joints)  # (S, T, H, 21, 3)
        self.points = stack(lambda s, i, side: s.hands[side].joints[:, kp_index[side]])  # (S, T, H, P, 3)
        self.points_vel = stack(lambda s, i, side: s.hands[side].joints_vel[:, kp_index[side]])
        self.tips = stack(lambda s, i, side: s.hands[side].joints[:, [4, 8, 12, 16, 20]])  # (S, T, H, 5, 3)
        self.tip_dist = stack(lambda s, i, side: s.hands[side].tip_object_dist)  # (S, T, H, 5)
        self.init_root_pos = stack(lambda s, i, side: inits[i][side].root_pos)
        self.init_root_quat = stack(lambda s, i, side: inits[i][side].root_quat)
        self.init_q = stack(lambda s, i, side: inits[i][side].q)

        def stack_obj(field: str) -> torch.Tensor | None:
            if not objects:
                return None
            return torch.stack(
                [torch.stack([_pad(getattr(seq.objects[o], field), T) for o in objects], 1) for seq in sequences]
            ).to(device)

        #: the objects with a part on a joint (the first sequence's; all must agree), in object order
        self.articulated = [o for o in objects if sequences[0].objects[o].articulated]
        for seq in sequences:
            if [o for o in objects if seq.objects[o].articulated] != self.articulated:
                raise ValueError(
                    f"sequences in one environment must share their objects: '{seq.name}' and "
                    f"'{sequences[0].name}' differ in which objects are articulated"
                )

        def stack_art(field: str) -> torch.Tensor | None:
            if not self.articulated:
                return None
            return torch.stack(
                [
                    torch.stack([_pad(getattr(seq.objects[o], field), T) for o in self.articulated], 1)
                    for seq in sequences
                ]
            ).to(device)

        self.art_q = stack_art("articulation")  # (S, T, A) or None
        self.art_dq = stack_art("articulation_vel")
        self.obj_pos = stack_obj("pos")  # (S, T, K, 3) or None
        self.obj_quat = stack_obj("quat")
        self.obj_lin_vel = stack_obj("lin_vel")
        self.obj_ang_vel = stack_obj("ang_vel")
        # robot-root targets: the wrist itself until the environment sets them (set_root_targets)
        self.root_pos, self.root_quat = self.wrist_pos, self.wrist_quat
        self._table: torch.Tensor | None = None
        self._layout: dict[str, tuple[int, int, tuple[int, ...]]] = {}

    def set_root_targets(self, pos: torch.Tensor, quat: torch.Tensor) -> None:
        """The robot-root targets ``(S, T, H, 3)`` and ``(S, T, H, 4)`` that :meth:`frame` returns as ``root_*``."""
        self.root_pos, self.root_quat = pos, quat
        self._table = None

    def _build_table(self) -> None:
        """Pack every tracked field into one ``(S T, D)`` table of ``TERM_DTYPE``: a lookup is then one gather."""
        S, T = self.wrist_pos.shape[:2]
        fields = FRAME_FIELDS + (OBJECT_FIELDS if self.obj_pos is not None else ())
        fields += ARTICULATION_FIELDS if self.art_q is not None else ()
        fields += tuple(LOOKAHEAD_FIELDS) if self.lookahead else ()
        # frame t + k of every row, clamped (the padding repeats each clip's last frame)
        ahead = (torch.arange(T, device=self.wrist_pos.device) + self.lookahead).clamp(max=T - 1)
        parts, col = [], 0
        for name in fields:
            if name in LOOKAHEAD_FIELDS:
                x = getattr(self, LOOKAHEAD_FIELDS[name]).index_select(1, ahead)
            else:
                x = getattr(self, _TABLE_SOURCE.get(name, name))
            shape = tuple(x.shape[2:])
            width = math.prod(shape)
            parts.append(x.reshape(S, T, width).to(TERM_DTYPE))
            self._layout[name] = (col, col + width, shape)
            col += width
        self._table = torch.cat(parts, -1).reshape(S * T, col)

    def lookup(self, seq: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """``(N, D)`` packed reference rows (``TERM_DTYPE``) at frames ``t`` ``(N,)`` of sequences ``seq`` ``(N,)``
        (clamped to each length); :meth:`unpack` names them."""
        return self.table().index_select(0, self.row_ids(seq, t))

    def row_ids(self, seq: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """``(N,)`` the rows of :meth:`table` at frames ``t`` of sequences ``seq`` (clamped to each length)."""
        return seq * self.wrist_pos.shape[1] + torch.minimum(t, self.length[seq] - 1)

    def table(self) -> torch.Tensor:
        """``(S T, D)`` the packed reference of every frame of every sequence (padded to the longest)."""
        if self._table is None:
            self._build_table()
        return self._table

    def unpack(self, rows: torch.Tensor) -> PackedRows:
        """Views ``{field: (N, ...)}`` of packed rows ``(N, D)`` from :meth:`lookup` (made as they are read)."""
        self.table()  # building it fixes the layout
        return PackedRows(rows, self._layout)

    @property
    def num_sequences(self) -> int:
        """``S``."""
        return len(self.names)

    def frame(self, seq: torch.Tensor, t: torch.Tensor, extra: tuple[str, ...] = ()) -> dict[str, torch.Tensor]:
        """Reference values (``TERM_DTYPE``) at frames ``t`` ``(N,)`` of sequences ``seq`` ``(N,)`` (clamped to each
        length).

        Args:
            seq: ``(N,)`` sequence indices.
            t: ``(N,)`` frames.
            extra: other per-frame fields to gather too, e.g. ``("joints", "wrist_pos")``.

        Returns:
            ``{field: (N, ...)}``: :data:`FRAME_FIELDS` (and :data:`OBJECT_FIELDS` with objects,
            :data:`ARTICULATION_FIELDS` with articulated ones), plus ``extra``.
        """
        out = dict(self.unpack(self.lookup(seq, t)))
        tc = torch.minimum(t, self.length[seq] - 1)
        out.update({k: getattr(self, k)[seq, tc].to(TERM_DTYPE) for k in extra})
        return out


def retargeted_inits(
    embodiment, sequences: list[Sequence], sides: list[str], settings=None
) -> list[dict[str, HandInit]]:
    """Initial robot states per sequence and side from batched keypoint IK (cached on disk per sequence).

    More than one sequence shows a progress bar (sequences done, ETA): a cold cache takes seconds per sequence.
    """
    from tqdm import tqdm

    from maniptrans.retarget import retarget_sequence

    bar = tqdm(sequences, desc=f"retarget ({embodiment.name})", unit="seq", disable=len(sequences) < 2, leave=False)
    return [hand_inits(retarget_sequence(seq, embodiment, settings, sides=sides)) for seq in bar]


def hand_inits(results: dict) -> dict[str, HandInit]:
    """Initial robot states per side from that side's :class:`~maniptrans.retarget.RetargetResult`."""
    return {s: HandInit(r.root_pos.float(), r.root_quat.float(), r.q.float()) for s, r in results.items()}
