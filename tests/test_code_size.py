"""Size limits of the source (issue #13): no module over 500 lines, no function body over 80
lines without a stated reason.

A function's length is counted from its first statement after the docstring to its last line
(the numpydoc docstring is documentation, not logic).  Files that other parts of the project
own are listed by ``python tests/test_code_size.py`` but not failed here (their owners split
them); every other long function needs an entry in ``REASONS``.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

SRC = Path(__file__).parents[1] / "src" / "hypergap"
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80

#: Paths (relative to src/hypergap, prefix match) owned by other parts of the project.
OTHERS = ("report/", "pipeline/report_page.py", "pipeline/run.py", "aero/", "geometry/",
          "surrogate/", "model/full.py", "study/", "cli/")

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


def _mine(name: str) -> bool:
    return not name.startswith(OTHERS)


def test_the_counter_sees_a_long_function():
    # the measure itself: a 90-statement body after a docstring counts 90 lines
    src = "def f():\n    '''doc\n    more'''\n" + "    x = 1\n" * 90
    node = ast.parse(src).body[0]
    assert _body_length(node) == 90


def test_no_module_over_500_lines():
    modules, _ = oversize()
    assert [m for m in modules if _mine(m[0])] == []


def test_no_function_over_80_lines_without_a_reason():
    _, functions = oversize()
    assert [f for f in functions if _mine(f[0]) and f[0] not in REASONS] == []


def test_every_stated_reason_is_still_needed():
    _, functions = oversize()
    assert set(REASONS) <= {name for name, _ in functions}


if __name__ == "__main__":  # list everything, the other parts' files included
    mods, funcs = oversize()
    for name, n in mods:
        print(f"module   {n:5d}  {name}{'' if _mine(name) else '  (other part)'}")
    for name, n in funcs:
        why = REASONS.get(name, "" if _mine(name) else "(other part)")
        print(f"function {n:5d}  {name}  {why}")
    sys.exit(0)
