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
    ("E_a", "E_a (deg/cm)", "{:.2f}"),
    ("SR_single", "SR single (%)", "{:.1f}"),
    ("SR_bimanual", "SR bimanual (%)", "{:.1f}"),
    ("rollouts", "Rollouts", "{}"),
)
MISSING = "-"
#: columns shown only when asked for or when a row has a value (rigid-only tables keep their old shape)
OPTIONAL = ("E_a",)


def _cell(value, fmt: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return MISSING
    return fmt.format(value)


def _has_value(rows: Sequence[dict], key: str) -> bool:
    return any(_cell(r.get(key), "{}") != MISSING for r in rows)


def format_markdown(rows: Sequence[dict], articulation: bool | None = None) -> str:
    """A Markdown table of summary rows (from :func:`maniptrans.eval.metrics.summarize`); NaN shows as ``-``.

    Args:
        rows: the summary rows.
        articulation: show the ``E_a`` column (deg for hinges, cm for slides); None shows it when a row has a
            value. Pass True when any rollout had an articulated object, so that the tables of one run share their
            columns even where no articulated rollout succeeded.
    """
    show = {k: (_has_value(rows, k) if articulation is None else articulation) for k in OPTIONAL}
    columns = [c for c in COLUMNS if show.get(c[0], True)]
    header = "| " + " | ".join(h for _, h, _ in columns) + " |"
    rule = "|" + "|".join("---" if k == "method" else "---:" for k, _, _ in columns) + "|"
    body = ["| " + " | ".join(_cell(r.get(k), f) for k, _, f in columns) + " |" for r in rows]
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
