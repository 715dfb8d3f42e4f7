"""End-to-end runs of ``python -m maniptrans`` from a foreign working directory."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.three_finger_hand import write_hand

SHADOW_JOINTS = (
    [f"{f}J{k}" for f in ("FF", "MF", "RF") for k in (4, 3, 2, 1)]
    + [f"LFJ{k}" for k in (5, 4, 3, 2, 1)]
    + [f"THJ{k}" for k in (5, 4, 3, 2, 1)]
)


def run_app(args, cwd, check=True, timeout=1800):  # a hang guard, several times the slowest measured run
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), "HYDRA_FULL_ERROR": "0"}
    proc = subprocess.run(
        [sys.executable, "-m", "maniptrans", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}")
    return proc


def test_info_prints_the_shadow_joints_and_saves_config(tmp_path):
    run_dir = tmp_path / "run"
    proc = run_app(["embodiment=shadow", "stage=info", f"hydra.run.dir={run_dir}"], cwd=tmp_path)
    for j in SHADOW_JOINTS:
        assert f"\n  {j} " in proc.stdout
    assert "dof=22" in proc.stdout
    result = json.loads((run_dir / "result.json").read_text())
    assert result["dof"] == {"right": 22, "left": 22}
    resolved = (run_dir / "resolved_config.yaml").read_text()
    assert "name: shadow" in resolved and "${" not in resolved


def test_multirun_over_four_hands(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(
        ["-m", "embodiment=inspire,shadow,allegro,mano", "stage=info", f"hydra.sweep.dir={sweep}"],
        cwd=tmp_path,
    )
    results = sorted(sweep.glob("*/result.json"))
    assert len(results) == 4
    assert {json.loads(p.read_text())["embodiment"] for p in results} == {
        "inspire",
        "shadow",
        "allegro",
        "mano",
    }


def test_help_and_cfg_job_from_any_directory(tmp_path):
    help_text = run_app(["--help"], cwd=tmp_path).stdout
    groups = next(line for line in help_text.splitlines() if line.startswith("embodiment: "))
    assert {"allegro", "inspire", "mano", "shadow"} <= set(groups.split(": ")[1].split(", "))
    assert "stage=info" in help_text
    job = run_app(["--cfg", "job", "embodiment=mano"], cwd=tmp_path).stdout
    assert "name: mano" in job and "timestep:" in job


def test_console_script_is_installed(tmp_path):
    exe = shutil.which("maniptrans") or str(Path(sys.executable).parent / "maniptrans")
    if not Path(exe).exists():
        pytest.skip("package not installed with its console script")
    proc = subprocess.run([exe, "--cfg", "job"], cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0 and "embodiment:" in proc.stdout


def test_added_hand_works_through_the_app(tmp_path):
    conf = write_hand(tmp_path / "myproject")
    base = ["embodiment=tri", f"hydra.searchpath=[file://{conf}]"]
    proc = run_app([*base, "stage=info", f"hydra.run.dir={tmp_path / 'info'}"], cwd=tmp_path)
    assert "embodiment: tri" in proc.stdout and "dof=6" in proc.stdout
    view = run_app([*base, "stage=view", f"hydra.run.dir={tmp_path / 'view'}"], cwd=tmp_path)
    result = json.loads((tmp_path / "view" / "result.json").read_text())
    if result["status"] == "ok":
        assert (tmp_path / "view" / "scene.png").stat().st_size > 1000
    else:
        assert "offscreen rendering failed" in result["reason"], view.stderr


def test_misspelled_body_fails_with_file_key_and_name(tmp_path):
    conf = write_hand(tmp_path / "myproject", body_typo=True)
    proc = run_app(
        ["embodiment=tri", f"hydra.searchpath=[file://{conf}]", f"hydra.run.dir={tmp_path / 'r'}"],
        cwd=tmp_path,
        check=False,
    )
    assert proc.returncode != 0
    err = proc.stderr + proc.stdout
    assert str(conf / "embodiment" / "tri.yaml") in err
    assert "keypoints.thumb_proximal[0].body" in err and "a1x" in err


def test_typo_in_yaml_key_fails_at_compose(tmp_path):
    conf = write_hand(tmp_path / "myproject")
    yaml = conf / "embodiment" / "tri.yaml"
    yaml.write_text(yaml.read_text().replace("root_body:", "root_bodyy:"))
    proc = run_app(["embodiment=tri", f"hydra.searchpath=[file://{conf}]"], cwd=tmp_path, check=False)
    assert proc.returncode != 0
    assert "Key 'root_bodyy' not in 'EmbodimentConfig'" in proc.stderr


def test_data_stage_writes_sequences_and_prints_summary(tmp_path, shared):
    track = shared / "data/human/dex_retargeting_mediapipe/human_joint_right.npy"
    run_dir = tmp_path / "data"
    proc = run_app(
        [
            "stage=data",
            "data=keypoints",
            f"data.path={track}",
            "data.preprocess.mirror=true",
            f"hydra.run.dir={run_dir}",
        ],
        cwd=tmp_path,
    )
    assert "human_joint_right_mirrored" in proc.stdout and "grasp_frames" in proc.stdout
    from maniptrans.data.npz import load_sequence

    files = sorted((run_dir / "sequences").glob("*.npz"))
    assert [f.stem for f in files] == ["human_joint_right", "human_joint_right_mirrored"]
    assert load_sequence(files[1]).sides == ["left"]


def test_runs_started_together_keep_separate_dirs_under_the_working_directory(tmp_path):
    """Two runs forked in the same second (no hydra.run.dir given) get their own run folders, under ./outputs of
    the working directory (not the checkout's)."""
    env = {**os.environ, "HYDRA_FULL_ERROR": "0"}
    cmd = [sys.executable, "-m", "maniptrans", "stage=info", "embodiment=allegro"]
    procs = [
        subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT) for _ in "ab"
    ]
    for p in procs:
        out, _ = p.communicate(timeout=600)
        assert p.returncode == 0, out.decode()[-2000:]
    results = sorted((tmp_path / "outputs").glob("*/*_info_allegro_*/result.json"))
    assert len(results) == 2, list((tmp_path / "outputs").rglob("*"))
    times = {p.parent.name.split("_")[0] for p in results}
    pids = {p.parent.name.rsplit("-", 1)[-1] for p in results}
    assert len(pids) == 2 and {str(p.pid) for p in procs} == pids
    print("run dirs:", [p.parent.name for p in results], "start seconds:", times)


def test_three_finger_hand_by_yaml_and_right_urdf_only(tmp_path):
    """A user's three-finger hand, right URDF only (the left mirrored by the YAML): its contract tests pass, and
    a short imitator run and a residual run on that imitator complete through the app."""
    conf = write_hand(tmp_path / "myproject", mirror_left=True)
    assert not (tmp_path / "myproject" / "embodiments" / "tri" / "left.urdf").exists()
    env = {**os.environ, "MANIPTRANS_CONF_DIRS": str(conf), "MANIPTRANS_CACHE": str(tmp_path / "cache")}
    root = Path(__file__).resolve().parents[2]
    contract = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/contract", "-k", "tri"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert contract.returncode == 0 and " passed" in contract.stdout, contract.stdout[-3000:]
    base = ["embodiment=tri", f"hydra.searchpath=[file://{conf}]", "sim.threads=1", "logger.progress=false"]
    info = run_app([*base, "stage=info", f"hydra.run.dir={tmp_path / 'info'}"], cwd=tmp_path)
    assert "embodiment: tri" in info.stdout and "dof=6" in info.stdout and "right_mirrored_x.urdf" in info.stdout
    small = ["stage.env.num_envs=16", "algo.horizon=16", "algo.minibatch_size=128", "stage.total_frames=1024"]
    imitator = tmp_path / "imitator"
    run_app(
        [
            *base,
            *small,
            "stage=imitator",
            "data=synthetic",
            "data.kind=hand_only",
            "data.num_sequences=2",
            "data.seconds=1.0",
            "stage.side=right",
            f"hydra.run.dir={imitator}",
        ],
        cwd=tmp_path,
        timeout=1800,
    )
    ckpt = json.loads((imitator / "result.json").read_text())["checkpoint"]
    residual = tmp_path / "residual"
    run_app(
        [
            *base,
            *small,
            "stage=residual",
            "data=synthetic",
            "data.num_sequences=1",
            "data.seconds=1.5",
            f"stage.imitator_ckpt.right={ckpt}",
            f"hydra.run.dir={residual}",
        ],
        cwd=tmp_path,
        timeout=1800,
    )
    result = json.loads((residual / "result.json").read_text())
    assert result["frames"] >= 1024 and result["diverged_envs"] == 0
