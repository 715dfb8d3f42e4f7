"""A task is built from its config node (``conf/task/<name>.yaml``): every term is an entry there.

Each entry of ``observations``, ``rewards``, ``terminations`` and ``curriculum`` is
``{_target_: <module.function>, _partial_: true, <params>}`` (Hydra's instantiate makes it a partial), or ``null``
to switch off an entry the task inherits. :func:`build_task` checks every entry against its function's signature,
so a misspelled or missing parameter fails when the env is built, naming the key.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import inspect
import typing
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from hydra.utils import instantiate
from omegaconf import OmegaConf

#: term kinds of a task node, and the positional arguments their functions take before the parameters
TERM_KINDS: dict[str, tuple[str, ...]] = {
    "observations": ("state", "next_ref", "ctx"),
    "rewards": ("state", "ref", "ctx"),
    "terminations": ("state", "ref", "ctx"),
    "curriculum": ("frames",),
}
#: the positional arguments of a task's ``object_assist`` wrench (:mod:`maniptrans.envs.object_assist`)
ASSIST_ARGS = ("state", "ref", "inertia", "gravity")


@dataclass(frozen=True)
class Task:
    """What a stage observes, is rewarded for and fails on (built by :func:`build_task`).

    Attributes:
        name: task name.
        observations: ``{group: term}``, each group an entry of ``("observation", group)``.
        rewards: ``{name: term}``; a term marked :func:`maniptrans.envs.rewards.per_group` adds one column per
            finger group.
        terminations: ``{name: term}``.
        curriculum: ``{name: schedule}`` (see :mod:`maniptrans.envs.curriculum`).
        object_assist: the virtual object controller's wrench (:mod:`maniptrans.envs.object_assist`), scaled by
            the ``object_assist`` curriculum term in training; None: no assist.
        check_after: frames of an episode before terminations apply.
        needs_objects: the sequences must have objects.
        init_noise: wrist/joint noise at reference state initialisation.
        config: the node it was built from (plain containers; checkpoints store it).
    """

    name: str
    observations: dict[str, Callable] = field(default_factory=dict)
    rewards: dict[str, Callable] = field(default_factory=dict)
    terminations: dict[str, Callable] = field(default_factory=dict)
    curriculum: dict[str, Callable] = field(default_factory=dict)
    object_assist: Callable | None = None
    check_after: int = 20
    needs_objects: bool = False
    init_noise: bool = True
    config: dict = field(default_factory=dict, compare=False, repr=False)

    def reward_names(self, group_names: Iterable[str]) -> list[str]:
        """The reward columns: each term's name, or the finger-group names for a per-group term."""
        out: list[str] = []
        for name, fn in self.rewards.items():
            out.extend(group_names if getattr(_function(fn), "per_group", False) else [name])
        return out


def _function(fn: Callable) -> Callable:
    return fn.func if isinstance(fn, functools.partial) else fn


def task_dirs(extra: Iterable[str | Path] = ()) -> list[Path]:
    """The ``task/`` folders searched for task files: this project's, then ``$MANIPTRANS_CONF_DIRS``' ones."""
    from maniptrans.config import conf_dir
    from maniptrans.embodiments.registry import env_conf_dirs

    return [Path(root) / "task" for root in [conf_dir(), *map(Path, extra), *env_conf_dirs()]]


def task_config(name: str, extra_dirs: Iterable[str | Path] = ()) -> dict:
    """The task node of ``conf/task/<name>.yaml`` with its defaults list applied (as Hydra composes it).

    Raises:
        FileNotFoundError: no such task file (the message lists the known tasks).
    """
    dirs = task_dirs(extra_dirs)
    path = next((d / f"{name}.yaml" for d in dirs if (d / f"{name}.yaml").is_file()), None)
    if path is None:
        known = sorted({p.stem for d in dirs for p in d.glob("*.yaml")})
        raise FileNotFoundError(f"no task '{name}' in {[str(d) for d in dirs]}; known tasks: {known}")
    node = yaml.safe_load(path.read_text()) or {}
    defaults = list(node.pop("defaults", []))
    if "_self_" not in defaults:  # as Hydra: a config without _self_ in its defaults comes after them
        defaults.append("_self_")
    merged = OmegaConf.create()
    for entry in defaults:
        if entry == "_self_":
            merged = OmegaConf.merge(merged, node)
        elif isinstance(entry, str) and entry.endswith("_schema"):
            continue
        elif isinstance(entry, str):
            merged = OmegaConf.merge(merged, task_config(entry, extra_dirs))
        else:
            raise ValueError(f"{path}: defaults entry {entry!r}: expected the name of another task file")
    return OmegaConf.to_container(merged, resolve=True)


def resolve_task_node(task: str | Mapping) -> dict:
    """A task node from a task name or a node (a ``DictConfig`` or a plain mapping)."""
    if isinstance(task, str):
        return task_config(task)
    if OmegaConf.is_config(task) or dataclasses.is_dataclass(task):  # a TaskConfig node or object
        return OmegaConf.to_container(OmegaConf.structured(task), resolve=True, enum_to_str=True)
    return dict(task)


def _check_params(fn: Callable, params: dict, positional: tuple[str, ...], where: str) -> dict:
    """``params`` checked against ``fn``'s keyword parameters; Enum-typed ones converted. Raises ValueError."""
    sig = inspect.signature(fn)
    try:
        sig.bind(*([None] * len(positional)), **params)
    except TypeError as e:
        wanted = [p for p in list(sig.parameters)[len(positional) :]]
        raise ValueError(f"{where}: {e} (parameters of {fn.__module__}.{fn.__qualname__}: {wanted})") from None
    hints = typing.get_type_hints(fn)
    out = dict(params)
    for key, value in params.items():
        kind = hints.get(key)
        if isinstance(kind, type) and issubclass(kind, enum.Enum):
            try:
                out[key] = kind(value)
            except ValueError:
                choices = [m.value for m in kind]
                raise ValueError(f"{where}.{key}: expected one of {choices}, got {value!r}") from None
    return out


def build_term(entry: Mapping, positional: tuple[str, ...], where: str) -> Callable:
    """One term entry -> a callable (``functools.partial`` of its function and parameters)."""
    if not isinstance(entry, Mapping) or "_target_" not in entry:
        expected = "{_target_: <module.function>, _partial_: true, <parameters>} or null"
        raise ValueError(f"{where}: expected {expected}, got {entry!r}")
    params = {k: v for k, v in entry.items() if not k.startswith("_")}
    try:
        fn = instantiate({"_target_": entry["_target_"], "_partial_": True})
    except Exception as e:  # noqa: BLE001 - Hydra wraps import errors in its own types
        raise ValueError(f"{where}._target_: cannot import {entry['_target_']!r} ({e})") from None
    fn = _function(fn)
    return functools.partial(fn, **_check_params(fn, params, positional, where))


def build_task(node: str | Mapping, where: str = "stage.env.task") -> Task:
    """The :class:`Task` of a task node (or of the task file of that name), every entry checked.

    Raises:
        ValueError: an entry that is not a term, an unknown or missing parameter, an Enum parameter out of its
            choices, or an unknown key; the message names the key.
    """
    cfg = resolve_task_node(node)
    known = {"name", "needs_objects", "check_after", "init_noise", "object_assist", *TERM_KINDS}
    if unknown := sorted(set(cfg) - known):
        raise ValueError(f"{where}: unknown keys {unknown}; a task has {sorted(known)}")
    if not cfg.get("name"):
        raise ValueError(f"{where}.name: missing")
    terms = {}
    for kind, positional in TERM_KINDS.items():
        entries = cfg.get(kind) or {}
        if not isinstance(entries, Mapping):
            raise ValueError(f"{where}.{kind}: expected a mapping of term entries, got {entries!r}")
        terms[kind] = {
            name: build_term(entry, positional, f"{where}.{kind}.{name}")
            for name, entry in entries.items()
            if entry is not None
        }
    if not terms["observations"]:
        raise ValueError(f"{where}.observations: a task needs at least one observation group")
    assist = cfg.get("object_assist")
    if assist is not None:
        assist = build_term(assist, ASSIST_ARGS, f"{where}.object_assist")
        if "object_assist" not in terms["curriculum"]:
            raise ValueError(
                f"{where}.object_assist: needs the schedule that scales it, curriculum.object_assist "
                "(e.g. a linear_ramp from 1 to 0)"
            )
    return Task(
        name=cfg["name"],
        check_after=int(cfg.get("check_after", 20)),
        needs_objects=bool(cfg.get("needs_objects", False)),
        init_noise=bool(cfg.get("init_noise", True)),
        object_assist=assist,
        config=cfg,
        **terms,
    )


def with_base_observations(task: str | Mapping, base_task: str) -> dict:
    """A residual task node turned into the one a residual base reads: the name and the observation groups of
    ``conf/task/<base_task>.yaml`` (e.g. ``residual_retarget``: ``retarget_action``) added to it, keeping every
    change the node has. A group the node already gives (e.g. a whole
    ``+stage.env.task.observations.wrist_feedback={_target_: ..., gains: [...]}``) stays as the node has it."""
    node = resolve_task_node(task)
    extra = task_config(base_task)
    node["name"] = extra["name"]
    observations = dict(node.get("observations") or {})
    for group, entry in (extra.get("observations") or {}).items():
        if observations.get(group) is None:
            observations[group] = entry
    node["observations"] = observations
    return node


#: the task file whose observation, reward and termination entries an articulated scene adds
ARTICULATION_TASK = "residual_articulated"


def with_articulation_terms(task: str | Mapping) -> dict:
    """A task node with the articulation entries of ``conf/task/residual_articulated.yaml`` added where it lacks
    them (an entry it has, even a null one, is kept): what a scene with an articulated object runs."""
    node = resolve_task_node(task)
    extra = task_config(ARTICULATION_TASK)
    base = task_config("residual")
    for kind in ("observations", "rewards", "terminations"):
        mine = dict(node.get(kind) or {})
        for name, entry in (extra.get(kind) or {}).items():
            if name in (base.get(kind) or {}):
                continue
            if name not in mine:
                mine[name] = entry
            elif isinstance(mine[name], Mapping) and "_target_" not in mine[name]:  # a partial override
                mine[name] = {**entry, **mine[name]}
        node[kind] = mine
    return node
