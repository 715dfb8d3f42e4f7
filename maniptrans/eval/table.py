"""The results table (shaped like the paper's Table 1) as Markdown and CSV, and per-rollout CSV; atomic writes."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path

from maniptrans.atomic import temp_path

#: Table columns: (row key, header, format)
COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("method", "Method", "{}"),
    ("E_r", "E_r (deg)", "{:.2f}"),
    ("E_t", "E_t (cm)", "{:.2f}"),
    ("E_j", "E_j (cm)", "{:.2f}"),
    ("E_ft", "E_ft (cm)", "{:.2f}"),
    ("SR_single", "SR single (%)", "{:.1f}"),
    ("SR_bimanual", "SR bimanual (%)", "{:.1f}"),
    ("rollouts", "Rollouts", "{}"),
)
MISSING = "-"


def _cell(value, fmt: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return MISSING
    return fmt.format(value)


def format_markdown(rows: Sequence[dict]) -> str:
    """A Markdown table of summary rows (from :func:`maniptrans.eval.metrics.summarize`); NaN shows as ``-``."""
    header = "| " + " | ".join(h for _, h, _ in COLUMNS) + " |"
    rule = "|" + "|".join("---" if k == "method" else "---:" for k, _, _ in COLUMNS) + "|"
    body = ["| " + " | ".join(_cell(r.get(k), f) for k, _, f in COLUMNS) + " |" for r in rows]
    return "\n".join([header, rule, *body])


def to_csv(rows: Sequence[dict], fieldnames: Sequence[str] | None = None) -> str:
    """CSV text of dict rows (columns: ``fieldnames``, default the union of the rows' keys in first-seen order)."""
    if fieldnames is None:
        fieldnames = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(fieldnames), extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if v is None or (isinstance(v, float) and math.isnan(v)) else v) for k, v in r.items()})
    return buf.getvalue()


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_path(path)
    tmp.write_text(text)
    tmp.replace(path)
    return path
