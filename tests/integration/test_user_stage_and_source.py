"""A stage and a data source added from a user's own folder: one YAML each naming its function, no project edits."""

import json
import os

from tests.integration.test_cli import run_app

PLUGIN = '''
from maniptrans.data.loaders import load_data
from maniptrans.data.loaders.npz import load_npz


def first_sequences(cfg):
    """A source of the user's: the first ``options.limit`` sequences of a folder of .npz files, by name."""
    return sorted(load_npz(cfg), key=lambda s: s.name)[: cfg.options.limit]


def count(cfg, run_dir):
    """A stage of the user's: load the configured data, report names and lengths."""
    seqs = load_data(cfg.data)
    print("greeting:", cfg.stage.greeting)
    return {"sequences": [s.name for s in seqs], "frames": [s.num_frames for s in seqs]}
'''
STAGE = "name: count\nrun: my_plugin.count\ngreeting: hello\n"
SOURCE = """defaults:
  - data_schema
  - _self_
name: first
loader: my_plugin.first_sequences
path: ${maniptrans_root:}/datasets/samples
options: {limit: 2}
"""


def test_a_stage_and_a_source_from_yaml_and_a_function(tmp_path, monkeypatch):
    (tmp_path / "conf" / "stage").mkdir(parents=True)
    (tmp_path / "conf" / "data").mkdir()
    (tmp_path / "my_plugin.py").write_text(PLUGIN)
    (tmp_path / "conf" / "stage" / "count.yaml").write_text(STAGE)
    (tmp_path / "conf" / "data" / "first.yaml").write_text(SOURCE)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    base = ["stage=count", "data=first", f"hydra.searchpath=[file://{tmp_path / 'conf'}]"]
    proc = run_app([*base, "stage.greeting=hi", f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path)
    assert "greeting: hi" in proc.stdout
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert result == {"sequences": ["bimanual_lift", "box_lid_open"], "frames": [241, 90]}  # the first two samples
    proc = run_app([*base, "data.options.limit=1", f"hydra.run.dir={tmp_path / 'one'}"], cwd=tmp_path)
    assert json.loads((tmp_path / "one" / "result.json").read_text())["sequences"] == ["bimanual_lift"]
    # a misspelled function fails before anything runs, naming the key
    bad = run_app([*base, "stage.run=my_plugin.cuont", f"hydra.run.dir={tmp_path / 'bad'}"], cwd=tmp_path, check=False)
    assert bad.returncode != 0
    assert "stage.run: cannot import 'my_plugin.cuont'" in bad.stderr
    assert not (tmp_path / "bad" / "result.json").exists()
