"""The shape the code keeps (issue 25): no function in nodes/tvsim over 80 lines with its docstring,
none in graph/ (the nodes, the supervisor) over 60."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "nodes" / "tvsim"
LIMIT, GRAPH_LIMIT = 80, 60


def _too_long(path: Path, limit: int, root: Path = ROOT) -> list[str]:
    return [f"{path.relative_to(root)}:{n.lineno} {n.name}: {n.end_lineno - n.lineno + 1} lines (limit {limit})"
            for n in ast.walk(ast.parse(path.read_text()))
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > limit]


def test_no_function_is_over_its_limit():
    files = sorted(PACKAGE.rglob("*.py"))
    assert len(files) > 80
    long = [x for f in files for x in _too_long(f, GRAPH_LIMIT if f.parent.name == "graph" else LIMIT)]
    assert not long, "functions to split:\n" + "\n".join(long)


def test_the_check_counts_a_long_function(tmp_path):
    src = tmp_path / "m.py"
    src.write_text("def f():\n" + "    x = 1\n" * 80 + "    return x\n")  # 82 lines
    assert _too_long(src, LIMIT, tmp_path) == ["m.py:1 f: 82 lines (limit 80)"]
    assert _too_long(src, 82, tmp_path) == []
