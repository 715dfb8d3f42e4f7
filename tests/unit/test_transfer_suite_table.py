"""The transfer suite's table over several seeds: every (sequence, seed) run counts, Retarget-Only once per clip."""

import json
from pathlib import Path

import pytest

from tests.benchmark_scripts import load_benchmark


@pytest.fixture(scope="module")
def suite():
    return load_benchmark("transfer_suite")


def _episode(method: str, success: bool, bimanual: bool, frame: int | None = None) -> dict:
    errors = {"E_r": 5.0, "E_t": 0.5, "E_j": 2.0, "E_ft": 2.0, "E_a": float("nan")}
    return {
        "method": method,
        "bimanual": bimanual,
        "success": success,
        "failure": "" if success else "object",
        "failure_frame": None if success else frame,
        "seq_len": 100,
        **errors,
    }


def _write(
    run_dir: Path, method: str, success: bool, bimanual: bool, frames: int = 300_000, floor: float | None = None
) -> None:
    run_dir.mkdir(parents=True)
    episodes = [_episode(method, success, bimanual, 40), _episode("retarget_only", False, bimanual, 9)]
    result = {"report": {"episodes": episodes}, "suite_wall_s": 100.0}
    if floor is not None:
        result["retarget_floor"] = {"E_j_cm": 2 * floor, "E_ft_cm": floor}
    if success:
        result["first_success"] = {"frames": frames}
    (run_dir / "result.json").write_text(json.dumps(result))


def test_seed_zero_keeps_the_single_seed_layout(suite, tmp_path):
    assert suite.run_dir_of(tmp_path, "clip", "maniptrans", 0) == tmp_path / "runs" / "clip" / "maniptrans"
    assert suite.run_dir_of(tmp_path, "clip", "rl_only", 2) == tmp_path / "runs" / "clip" / "rl_only-seed2"


def test_the_success_rate_counts_every_seed_and_retarget_only_once(suite, tmp_path):
    names = ["single_a", "bimanual_b"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False, 200_000)
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 1), "maniptrans", False, False)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 0), "maniptrans", False, True)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 1), "maniptrans", True, True, 400_000)
    _write(suite.run_dir_of(tmp_path, "single_a", "retarget_residual", 1), "retarget_residual", True, False)
    rows = {
        line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:]]
        for line in suite.table(tmp_path, names, seeds=(0, 1)).splitlines()
        if line.startswith("| ") and not line.startswith("| method")
    }
    sr_single, sr_bi, *_, done, failures, wall, frames = rows["maniptrans"][:-1]
    assert (sr_single, sr_bi, done) == ("50", "50", "4")
    assert failures == "object@40/100 x2" and frames == "300k"
    # Retarget-Only: once per sequence, from seed 0's runs (ManipTrans's first)
    assert rows["retarget_only"][0:2] == ["0", "0"] and rows["retarget_only"][-5] == "2"
    # a method run with one seed only: that run
    assert rows["retarget_residual"][0:2] == ["100", "-"]
    # the single-seed table reads seed 0 alone
    single = suite.table(tmp_path, names).splitlines()
    row = next(line for line in single if line.startswith("| maniptrans"))
    assert row.split("|")[2:4] == [" 100 ", " 0 "]


def test_retarget_only_comes_from_whichever_method_ran(suite, tmp_path):
    names = ["single_a", "bimanual_b"]
    for name, bimanual in (("single_a", False), ("bimanual_b", True)):
        for method in ("retarget_residual", "maniptrans_capture"):
            _write(suite.run_dir_of(tmp_path, name, method, 0), method, True, bimanual)
    row = next(x for x in suite.table(tmp_path, names).splitlines() if x.startswith("| retarget_only"))
    cells = [c.strip() for c in row.split("|")[2:]]
    assert cells[0:2] == ["0", "0"] and cells[-5] == "2"  # one rollout per sequence, not one per method


def test_the_kinematic_floor_is_averaged_once_per_sequence(suite, tmp_path):
    names = ["single_a", "bimanual_b", "single_c"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False, floor=1.0)
    _write(suite.run_dir_of(tmp_path, "single_a", "rl_only", 0), "rl_only", False, False, floor=1.0)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 0), "maniptrans", False, True, floor=2.0)
    _write(suite.run_dir_of(tmp_path, "single_c", "maniptrans", 0), "maniptrans", False, False)  # an older result
    line = next(x for x in suite.table(tmp_path, names).splitlines() if x.startswith("Kinematic retargeting"))
    assert "2 sequences" in line and "E_j 3.00 cm" in line and "E_ft 1.50 cm" in line
    _write(suite.run_dir_of(tmp_path, "none", "maniptrans", 0), "maniptrans", True, False)
    assert "Kinematic" not in suite.table(tmp_path, ["none"])


def test_the_floor_table_retargets_a_suite_clip_without_training(suite, tmp_path):
    clips = suite.make_clips(tmp_path, ["single_box_2s"])
    text = suite.floor_table(clips, ["single_box_2s"], "inspire", [])
    row = next(line for line in text.splitlines() if line.startswith("| single_box_2s"))
    e_j, e_ft, tips = (c.strip() for c in row.split("|")[2:5])
    per_tip = [float(x) for x in tips.split(",")]
    assert len(per_tip) == 5 and 0 < float(e_ft) < 5 and 0 < float(e_j) < 5
    assert abs(sum(per_tip) / 5 - float(e_ft)) < 0.01  # one hand: E_ft is the mean of its five fingertips
    assert "| mean of 1 |" in text


def _budget_and_stop(suite, argv: list[str]) -> tuple[str, list[str]]:
    args = suite.parse_args(argv)
    cmd = suite.run_command(Path("clips"), Path("run"), "single_box_2s", "maniptrans", 0, args)
    (frames,) = [a for a in cmd if a.startswith("stage.total_frames=")]
    return frames, [a for a in cmd if a.startswith("stage.early_stop")]


def test_the_long_protocol_sets_the_budget_and_turns_the_early_stop_off(suite):
    assert _budget_and_stop(suite, []) == (f"stage.total_frames={suite.FRAMES}", [])
    assert _budget_and_stop(suite, ["--long"]) == (
        f"stage.total_frames={suite.LONG_FRAMES}",
        ["stage.early_stop=false"],
    )
    # an explicit budget wins; a user's own override comes after the protocol's, so Hydra takes the user's
    frames, stops = _budget_and_stop(suite, ["--long", "--frames", "1000000", "stage.early_stop=true"])
    assert (frames, stops) == ("stage.total_frames=1000000", ["stage.early_stop=false", "stage.early_stop=true"])


@pytest.mark.parametrize(
    ("method", "base", "task"),
    [
        ("maniptrans", "imitator", "residual"),
        ("rl_only", "none", "residual"),
        ("retarget_residual", "retarget", "residual"),
        ("maniptrans_retarget_joints", "imitator_wrist", "residual"),
        ("maniptrans_capture", "imitator_wrist", "residual_lookahead"),
    ],
)
def test_every_method_composes_into_the_main_jobs_config(suite, method, base, task):
    from maniptrans.config import compose_config

    cmd = suite.run_command(Path("clips"), Path("run"), "single_box_2s", method, 0, suite.parse_args([]))
    overrides = [a for a in cmd[3:] if not a.startswith("hydra.")]  # after `python -m maniptrans`
    cfg = compose_config(overrides)
    assert (cfg.stage.base, cfg.stage.env.task.name) == (base, task)
    capture = method == "maniptrans_capture"
    assert cfg.stage.env.lookahead_frames == (6 if capture else 0)
    assert (cfg.embodiment.retarget.coupling_weight or 0.0) == (10.0 if capture else 0.0)


def test_the_per_clip_table_lists_each_seed_and_counts_the_passes(suite, tmp_path):
    names = ["single_a", "bimanual_b"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False, 200_000)
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 1), "maniptrans", False, False)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 1), "maniptrans", True, True, 400_000)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "retarget_residual", 0), "retarget_residual", False, True)
    lines = suite.per_clip_table(tmp_path, names, seeds=(0, 1)).splitlines()
    header = [c.strip() for c in lines[2].split("|")[1:-1]]
    assert header == ["clip", "retarget_only", "maniptrans", "retarget_residual"]
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]] for line in lines[4:]}
    assert rows["single_a"] == ["object@9", "200k / object@40/100", "- / -"]
    # seed 0 of bimanual_b ran only Retarget+Residual: Retarget-Only's cell comes from that run
    assert rows["bimanual_b"] == ["object@9", "- / 400k", "object@40/100 / -"]
    assert rows["passed"] == ["0 of 2", "2 of 3", "0 of 1"]


def test_the_common_passes_table_averages_only_the_runs_every_method_passed(suite, tmp_path):
    names = ["single_a", "bimanual_b"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False, 200_000)
    _write(suite.run_dir_of(tmp_path, "single_a", "retarget_residual", 0), "retarget_residual", True, False, 600_000)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 0), "maniptrans", True, True, 100_000)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "retarget_residual", 0), "retarget_residual", False, True)
    text = suite.common_passes_table(tmp_path, names)
    assert text.startswith("over the 1 (clip, seed) runs that every method (maniptrans, retarget_residual) passed")
    rows = {line.split("|")[1].strip(): line.split("|")[-2].strip() for line in text.splitlines()[4:]}
    # bimanual_b is left out: Retarget+Residual failed it, so ManipTrans's 100k there does not count
    assert rows == {"maniptrans": "200k", "retarget_residual": "600k"}


def test_retarget_only_comes_from_a_later_seed_when_the_first_has_no_run(suite, tmp_path):
    names = ["single_a", "bimanual_b"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 1), "maniptrans", True, True)
    _write(suite.run_dir_of(tmp_path, "bimanual_b", "maniptrans", 2), "maniptrans", True, True)
    row = next(x for x in suite.table(tmp_path, names, seeds=(0, 1, 2)).splitlines() if x.startswith("| retarget_only"))
    cells = [c.strip() for c in row.split("|")[2:]]
    assert cells[0:2] == ["0", "0"] and cells[-5] == "2"
    per_clip = suite.per_clip_table(tmp_path, names, seeds=(0, 1, 2)).splitlines()
    assert per_clip[5].split("|")[2].strip() == "object@9"  # bimanual_b's, from seed 1


def test_the_budget_table_counts_a_run_at_each_budget_it_reached(suite, tmp_path):
    """At budget B a run passes when its first success came within B frames; a failure counts at the budgets it
    trained through, and a run that stopped short of B without a success is left out of B's column."""
    names = ["single_a", "single_b", "single_c", "bimanual_d"]
    _write(suite.run_dir_of(tmp_path, "single_a", "maniptrans", 0), "maniptrans", True, False, 200_000)
    _write(suite.run_dir_of(tmp_path, "single_b", "maniptrans", 0), "maniptrans", True, False, 600_000)
    _write(suite.run_dir_of(tmp_path, "single_c", "maniptrans", 0), "maniptrans", False, False)
    _write(suite.run_dir_of(tmp_path, "bimanual_d", "maniptrans", 0), "maniptrans", False, True)
    for name, frames in (("single_c", 2_000_000), ("bimanual_d", 300_000)):  # trained frames of the failures
        f = suite.run_dir_of(tmp_path, name, "maniptrans", 0) / "result.json"
        f.write_text(json.dumps({**json.loads(f.read_text()), "frames": frames}))
    text = suite.budget_table(tmp_path, names, (0,), [250_000, 500_000, 1_000_000])
    assert "| 250k | 500k | 1M |" in text
    row = next(line for line in text.splitlines() if line.startswith("| maniptrans "))
    cells = [c.strip() for c in row.split("|")[2:-1]]
    # 250k: a of a, b, c single; d's failure at 300k frames counts; 500k and 1M: d stopped short, left out
    assert cells == ["33 / 0", "33 / -", "67 / -", "4 / 3 / 3"]
