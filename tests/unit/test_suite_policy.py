"""The test suite's own rules: subprocess timeouts are hang guards, and slow tests show their durations.

A CLI test with a hard 300 s timeout failed a fresh CI run on a loaded machine; its runs take about a minute.
"""

import re
import tomllib
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
#: the shortest timeout allowed for a test's subprocess or wait (s): several times the slowest measured run
MIN_HANG_GUARD_S = 600


def test_subprocess_timeouts_are_hang_guards():
    short = []
    for path in TESTS.rglob("*.py"):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            for value in re.findall(r"\btimeout=(\d+)", line):
                if int(value) < MIN_HANG_GUARD_S:
                    short.append(f"{path.relative_to(TESTS)}:{n}: timeout={value}")
    assert not short, short


def test_pytest_prints_the_slowest_tests():
    config = tomllib.loads((TESTS.parent / "pyproject.toml").read_text())
    assert "--durations=" in config["tool"]["pytest"]["ini_options"]["addopts"]
