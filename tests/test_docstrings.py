"""models/ is a library with a face: every public module, class, function and method has a
docstring (ruff D1 on models/, ruff.toml), each parameter is described (ruff D417), and here:
a function that takes parameters has a numpydoc ``Parameters`` section, one that returns a value
a ``Returns`` (or ``Yields``) section. Properties are attributes: a one-line docstring."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "nodes" / "tvsim" / "models"


def _returns_value(fn: ast.FunctionDef) -> bool:
    """Whether ``fn`` itself (not a nested function) returns or yields a value."""
    todo = list(fn.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, ast.Return) and node.value is not None:
            return not (isinstance(node.value, ast.Constant) and node.value.value is None)
        if isinstance(node, (ast.Yield, ast.YieldFrom)):
            return True
        todo.extend(ast.iter_child_nodes(node))
    return False


def _is_property(fn: ast.FunctionDef) -> bool:
    return any((isinstance(d, ast.Name) and d.id in ("property", "cached_property"))
               or (isinstance(d, ast.Attribute) and d.attr in ("setter", "cached_property")) for d in fn.decorator_list)


def _public(body, prefix: str = ""):
    """(qualified name, node) of the public classes, functions and methods."""
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)) and not node.name.startswith("_"):
            yield prefix + node.name, node
            if isinstance(node, ast.ClassDef):
                yield from _public(node.body, prefix + node.name + ".")


def _problems(path: Path, root: Path = ROOT) -> list[str]:
    out = []
    for name, node in _public(ast.parse(path.read_text()).body):
        doc = ast.get_docstring(node) or ""
        where = f"{path.relative_to(root)}::{name}"
        if not doc:
            out.append(f"{where}: no docstring")
            continue
        if isinstance(node, ast.ClassDef) or _is_property(node):
            continue
        args = [a.arg for a in node.args.posonlyargs + node.args.args + node.args.kwonlyargs if a.arg not in ("self", "cls")]
        if args and "\nParameters\n" not in f"\n{doc}":
            out.append(f"{where}: no Parameters section for {', '.join(args)}")
        if _returns_value(node) and "\nReturns\n" not in doc and "\nYields\n" not in doc:
            out.append(f"{where}: returns a value but has no Returns section")
    return out


def test_every_public_definition_of_models_has_a_numpydoc_docstring():
    files = sorted(MODELS.rglob("*.py"))
    assert len(files) > 30
    problems = [p for f in files for p in _problems(f)]
    assert not problems, "numpydoc sections missing:\n" + "\n".join(problems)


def test_the_check_sees_a_missing_section(tmp_path):
    src = tmp_path / "m.py"
    src.write_text('def f(a):\n    """Twice a."""\n    return 2 * a\n\n\nclass C:\n    def g(self):\n        return 1\n')
    assert [p.split("::")[1] for p in _problems(src, tmp_path)] == [
        "f: no Parameters section for a", "f: returns a value but has no Returns section", "C: no docstring",
        "C.g: no docstring"]
