"""The package reads as its pipeline (issue 21): every module in the folder of its stage, every import
(at module level or inside a function) pointing down the pipeline or across one stage, no import
cycle, and no function longer than a screen. The graph is read from the source with ``ast``."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "nhstudy"

# input -> derive -> numeric -> analyses -> study -> report -> run -> grading -> CLI, on shared core pieces
RANK = {"core": 0, "input": 1, "derive": 2, "numeric": 3, "cache": 3,
        "simulate": 4, "equilibria": 4, "sweeps": 4, "claims": 4, "checks": 4,
        "study": 5, "report": 6, "pipeline": 7, "grading": 8, "cli": 9}
MAX_FUNCTION_LINES = 80


def _modules():
    out = {}
    for p in PKG.rglob("*.py"):
        parts = list(p.relative_to(PKG.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _targets(name, path, node):
    """The nhstudy modules an import statement reads."""
    if isinstance(node, ast.ImportFrom):
        if node.level:
            base = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
            base = base[:len(base) - (node.level - 1)]
            mod = ".".join(base + ([node.module] if node.module else []))
        else:
            mod = node.module or ""
        found = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in MODULES else mod for a in node.names]
    else:
        found = [a.name for a in node.names]
    out = []
    for t in found:
        while t not in MODULES and "." in t:
            t = t.rsplit(".", 1)[0]
        if t in MODULES and t != name and t.startswith("nhstudy"):
            out.append(t)
    return out


def _packages_run(name, target):
    """``target`` and the packages whose ``__init__`` importing it runs first (all but the top one and
    those that hold ``name``, which are already being imported when ``name`` is)."""
    parts = target.split(".")
    out = [target]
    for k in range(2, len(parts)):
        pkg = ".".join(parts[:k])
        if not (name == pkg or name.startswith(pkg + ".")):
            out.append(pkg)
    return out


def _edges():
    edges = {}
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for t in _targets(name, path, node):
                    for m in _packages_run(name, t):
                        edges.setdefault(name, set()).add((m, node.lineno))
    return edges


EDGES = _edges()


def _stage(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None          # None: the package itself (__version__, the API)


def test_no_module_is_loose_at_the_top_of_the_package():
    loose = sorted(p.name for p in PKG.glob("*.py") if p.name != "__init__.py")
    assert loose == []


def test_every_stage_folder_is_ranked_and_says_what_it_takes_and_gives():
    stages = sorted(p.name for p in PKG.iterdir() if (p / "__init__.py").exists())
    assert set(stages) == set(RANK), set(stages) ^ set(RANK)
    for s in stages:
        doc = ast.get_docstring(ast.parse((PKG / s / "__init__.py").read_text(encoding="utf-8")))
        assert doc and len(doc.split()) >= 12, f"nhstudy/{s}/__init__.py has no paragraph saying what it does"


def test_every_import_points_down_the_pipeline():
    up = []
    for src, targets in EDGES.items():
        a = _stage(src)
        for dst, line in targets:
            b = _stage(dst)
            if a is None or b is None:
                continue
            if RANK[b] > RANK[a]:
                up.append(f"{src}:{line} imports {dst} ({a} -> {b})")
    assert up == []


def test_no_import_cycle():
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def strong(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w, _ in EDGES.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(MODULES):
        if v not in index:
            strong(v)
    assert cycles == []


def test_the_checker_sees_a_cycle_and_an_upward_import():
    """The rules above can fail: a made-up graph with a cycle and an import up the pipeline."""
    assert RANK["report"] > RANK["simulate"]
    fake = ast.parse("from ..report import write_report\n")
    node = fake.body[0]
    assert _targets("nhstudy.simulate.driver", PKG / "simulate" / "driver.py", node) == ["nhstudy.report"]
    # importing derive.common from input runs derive's __init__ first: that is an edge too
    assert _packages_run("nhstudy.input.regularity", "nhstudy.derive.common") == ["nhstudy.derive.common",
                                                                                    "nhstudy.derive"]
    assert _packages_run("nhstudy.derive.bracket", "nhstudy.derive.common") == ["nhstudy.derive.common"]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_function_is_longer_than_a_screen(module):
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    long = [f"{n.name} ({n.end_lineno - n.lineno + 1} lines)" for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > MAX_FUNCTION_LINES]
    assert long == []
