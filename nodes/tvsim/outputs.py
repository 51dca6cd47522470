"""The files a command writes: CSV tables of rows, and matplotlib figures without a display."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

__all__ = ["pyplot", "write_rows_csv"]


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend (PNG files, no display); imported on first use, not at start-up."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def write_rows_csv(path: Path, rows: list[dict]) -> None:
    """One CSV file of ``rows`` (dicts with the same keys, the first row's order), its folder made if missing."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
