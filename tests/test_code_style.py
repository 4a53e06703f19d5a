"""The house rules a reader relies on, checked on the source: short functions, documented arguments."""

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "bubblerep"
# the numerical kernels stay whole, each saying why in its docstring
KERNELS = {"solve_batch", "dop853_step"}
MAX_LINES = 80
# the library's packages, whose public functions state their arguments and returns with units
DOCUMENTED_PACKAGES = ("envs", "agents", "solvers", "experiments")


def _functions(path: Path):
    """(qualified name, node) of every function and method of a module, nested ones included."""
    def visit(body, prefix):
        for node in body:
            if isinstance(node, ast.ClassDef):
                yield from visit(node.body, f"{prefix}{node.name}.")
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield f"{prefix}{node.name}", node
                yield from visit(node.body, f"{prefix}{node.name}.")

    yield from visit(ast.parse(path.read_text()).body, "")


def _public_api(path: Path):
    """The public functions and methods of a module (``__init__`` included, properties and nested ones not)."""
    def visit(body, prefix):
        for node in body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                yield from visit(node.body, f"{prefix}{node.name}.")
            elif isinstance(node, ast.FunctionDef) and (not node.name.startswith("_") or node.name == "__init__"):
                decorators = [ast.unparse(d) for d in node.decorator_list]
                if "property" not in decorators and not any(d.endswith(".setter") for d in decorators):
                    yield f"{prefix}{node.name}", node

    yield from visit(ast.parse(path.read_text()).body, "")


def _undocumented(node: ast.FunctionDef) -> list[str]:
    doc = ast.get_docstring(node) or ""
    args = [a.arg for a in node.args.args + node.args.kwonlyargs if a.arg not in ("self", "cls")]
    returns = node.returns is not None and ast.unparse(node.returns) != "None"
    missing = ["Args"] if (args or node.args.vararg) and "Args:" not in doc else []
    return missing + (["Returns"] if returns and "Returns:" not in doc else [])


def test_no_function_outside_the_kernels_is_longer_than_80_lines():
    long = [f"{path.relative_to(SRC)}:{node.lineno} {name} ({node.end_lineno - node.lineno + 1} lines)"
            for path in sorted(SRC.rglob("*.py")) for name, node in _functions(path)
            if node.end_lineno - node.lineno + 1 > MAX_LINES and name not in KERNELS]
    assert not long, long


def test_the_kernels_say_why_they_stay_whole():
    found = {name: ast.get_docstring(node) or "" for path in sorted(SRC.rglob("*.py"))
             for name, node in _functions(path) if name in KERNELS}
    assert set(found) == KERNELS
    assert all("stays whole" in doc for doc in found.values()), found


def test_every_public_function_of_the_library_states_its_args_and_returns():
    missing = [f"{path.relative_to(SRC)}:{node.lineno} {name}: {' and '.join(parts)}"
               for package in DOCUMENTED_PACKAGES for path in sorted((SRC / package).glob("*.py"))
               for name, node in _public_api(path) if (parts := _undocumented(node))]
    assert not missing, "\n".join(missing)


def test_the_docstring_check_finds_a_missing_section():
    node = ast.parse('def f(x_over_lambda) -> float:\n    """Only a summary."""\n').body[0]
    assert _undocumented(node) == ["Args", "Returns"]
