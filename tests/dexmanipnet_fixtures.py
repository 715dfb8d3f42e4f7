"""Hand-built rollouts (random arrays of the right shapes) for the DexManipNet export tests, and a writer driver
that a subprocess test runs and kills."""

from __future__ import annotations

import numpy as np

from maniptrans.eval.rollout import HandRollout, ObjectRollout, Rollout


def _states(rng, T, *lead):
    s = rng.normal(size=(T, *lead, 13))
    q = rng.normal(size=(T, *lead, 4))
    s[..., 3:7] = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return s


def make_rollout(
    seed=0, sides=("right",), num_objects=1, T=12, n=6, B=4, P=8, dtype=np.float32, sequence="seq_a", terminated=False
) -> Rollout:
    """A rollout of random numbers with every field set; ``q`` is float64, the rest ``dtype``."""
    rng = np.random.default_rng(seed)
    hands = {}
    for side in sides:
        hands[side] = HandRollout(
            side=side,
            joint_names=[f"{side[0]}j{i}" for i in range(n)],
            body_names=[f"{side[0]}b{i}" for i in range(B)],
            q=rng.normal(size=(T, n)),
            dq=rng.normal(size=(T, n)).astype(dtype),
            state=_states(rng, T).astype(dtype),
            joint_state=_states(rng, T, B).astype(dtype),
            tip_force=rng.normal(size=(T, 5, 3)).astype(dtype),
            keypoints=rng.normal(size=(T, P, 3)).astype(dtype),
            ref_keypoints=rng.normal(size=(T, P, 3)).astype(dtype),
            tips=rng.normal(size=(T, 5, 3)).astype(dtype),
            ref_tips=rng.normal(size=(T, 5, 3)).astype(dtype),
            human_keypoints=rng.normal(size=(T, 21, 3)).astype(dtype),
        )
    objects = [
        ObjectRollout(
            name=f"obj{k}",
            mesh_path=f"primitive:box:0.05,0.05,0.{k + 1}",
            state=_states(rng, T).astype(dtype),
            ref_pos=rng.normal(size=(T, 3)).astype(dtype),
            ref_quat=_states(rng, T)[:, 3:7].astype(dtype),
        )
        for k in range(num_objects)
    ]
    A = 6 * len(sides) + n * len(sides)
    actions = rng.uniform(-1, 1, size=(T, A)).astype(dtype)
    actions[0] = 0
    reward = rng.uniform(0, 1, size=T).astype(dtype)
    reward[0] = 0
    return Rollout(
        sequence=sequence,
        embodiment="inspire",
        method="retarget_only",
        fps=60.0,
        start_frame=int(rng.integers(0, 5)),
        seq_len=T + 7,
        terminated=terminated,
        hands=hands,
        objects=objects,
        actions=actions,
        reward=reward,
        description="single: a test rollout",
    )


SEQUENCES = [
    ("seq_a", ("right",), 1),
    ("seq_b", ("left",), 0),
    ("seq_c", ("right", "left"), 2),
    ("seq_d", ("right",), 1),
]


def export_all(root, T=40) -> None:
    """Write every sequence of :data:`SEQUENCES` not yet complete (two rollouts each: one success, one failure)."""
    from maniptrans.export.dexmanipnet import sequence_dir_name, write_rollouts
    from maniptrans.export.manifest import completed, remove_stale_temp

    remove_stale_temp(root)
    done = completed(root) if (root / "manifest.json").exists() else {}
    for i, (name, sides, k) in enumerate(SEQUENCES):
        if sequence_dir_name(name, sides) in done:
            continue
        rs = [make_rollout(10 * i + j, sides, k, T=T, sequence=name) for j in range(2)]
        write_rollouts(root, name, rs, [True, False], filter_alpha=0.4)


if __name__ == "__main__":  # python -m tests.dexmanipnet_fixtures ROOT [DIE_AT_REPLACE]
    import os
    import sys
    from pathlib import Path

    root = Path(sys.argv[1])
    if len(sys.argv) > 2:  # simulate a kill: the process dies instead of performing its N-th os.replace
        die_at, calls, real = int(sys.argv[2]), [0], os.replace

        def replace(src, dst):
            calls[0] += 1
            if calls[0] == die_at:
                os._exit(137)
            real(src, dst)

        os.replace = replace
    export_all(root)
