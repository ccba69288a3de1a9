"""Size limits of the source (issue #13): no module over 500 lines, no function body over 80
lines without a stated reason.

A function's length is counted from its first statement after the docstring to its last line
(the numpydoc docstring is documentation, not logic).  Every file of src/hypergap is checked;
a long function kept whole needs an entry in ``REASONS``.  ``python tests/test_code_size.py``
lists the modules and functions over the limits.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

SRC = Path(__file__).parents[1] / "src" / "hypergap"
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80

#: Long functions kept whole, with the reason.
REASONS = {
    "export/jsbsim.py:aircraft_xml": "one f-string template of the JSBSim aircraft file; "
                                     "splitting it would scatter one XML document",
}


def _body_length(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    body = node.body
    first = body[0]
    if (len(body) > 1 and isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
            and isinstance(first.value.value, str)):
        first = body[1]
    return node.end_lineno - first.lineno + 1


def oversize() -> tuple[list[tuple[str, int]], list[tuple[str, int]]]:
    """(modules over the limit, functions over the limit) as (name, lines), for all of src."""
    modules, functions = [], []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        text = path.read_text(encoding="utf-8")
        n = len(text.splitlines())
        if n > MAX_MODULE_LINES:
            modules.append((rel, n))
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = _body_length(node)
                if length > MAX_FUNCTION_LINES:
                    functions.append((f"{rel}:{node.name}", length))
    return modules, functions


def test_the_counter_sees_a_long_function():
    # the measure itself: a 90-statement body after a docstring counts 90 lines
    src = "def f():\n    '''doc\n    more'''\n" + "    x = 1\n" * 90
    node = ast.parse(src).body[0]
    assert _body_length(node) == 90


def test_the_walk_reaches_the_source_tree():
    # the limits below would pass vacuously on a wrong SRC path: the walk must find the real
    # tree, the modules split last for issue #13 among them (no part of src is exempt)
    seen = {p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")}
    assert {"aero/loads.py", "geometry/engine.py", "surrogate/fitting.py",
            "surrogate/sampling.py", "export/jsbsim.py"} <= seen


def test_no_module_over_500_lines():
    modules, _ = oversize()
    assert modules == []


def test_no_function_over_80_lines_without_a_reason():
    _, functions = oversize()
    assert [f for f in functions if f[0] not in REASONS] == []


def test_every_stated_reason_is_still_needed():
    _, functions = oversize()
    assert set(REASONS) <= {name for name, _ in functions}


if __name__ == "__main__":  # list everything over the limits, with the stated reasons
    mods, funcs = oversize()
    for name, n in mods:
        print(f"module   {n:5d}  {name}")
    for name, n in funcs:
        print(f"function {n:5d}  {name}  {REASONS.get(name, '')}")
    sys.exit(0)
