"""Which source files a stage runs: the package modules its entry modules import, transitively.

The pipeline hashes these files into each rule's params, so an edit reruns
exactly the stages whose code it touches. Imports are read from the source
(``ast``), also those inside functions (the CLI and the stages import lazily),
but not those under ``if TYPE_CHECKING:`` (they never run). For package ``__init__``
modules and the modules named ``shallow`` only the module-level imports are followed,
so lazy imports of every stage (the CLI's, a package's factories) do not tie all stages
together.
Standard library only: Snakemake imports this while parsing the workflow.
"""

from __future__ import annotations

import ast
import functools
import hashlib
from collections.abc import Mapping
from pathlib import Path

PACKAGE = "bubblerep"
ROOT = Path(__file__).resolve().parent.parent  # the package folder


def module_file(name: str, root: Path = ROOT) -> Path | None:
    """The file of package module ``name`` (dotted, ``bubblerep.`` first) under ``root``, or None."""
    if name != PACKAGE and not name.startswith(PACKAGE + "."):
        return None
    parts = name.split(".")[1:]
    base = root.joinpath(*parts)
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _module_name(file: Path, root: Path) -> str:
    parts = list(file.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join([PACKAGE, *parts])


@functools.cache
def _import_statements(source: str, filename: str,
                       top_level_only: bool) -> tuple[tuple[int | None, str, tuple[str, ...]], ...]:
    """(level, module, names) of each import of ``source``, level None for ``import m``: parsed once per text,
    since every rule's closure reads the same files (36 closures: 7 s of a dry run otherwise)."""
    tree = ast.parse(source, filename=filename)
    statements = []
    for node in tree.body if top_level_only else _walk_run_time(tree):
        if isinstance(node, ast.Import):
            statements.append((None, "", tuple(alias.name for alias in node.names)))
        elif isinstance(node, ast.ImportFrom):
            statements.append((node.level, node.module or "", tuple(alias.name for alias in node.names)))
    return tuple(statements)


def _type_checking_only(node: ast.AST) -> bool:
    test = getattr(node, "test", None) if isinstance(node, ast.If) else None
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _walk_run_time(tree: ast.AST):
    """``ast.walk`` without the ``if TYPE_CHECKING:`` blocks: imports for annotations never run."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        todo.extend(child for child in ast.iter_child_nodes(node) if not _type_checking_only(child))


def _imports(file: Path, top_level_only: bool, root: Path) -> set[str]:
    """Package modules imported by ``file`` (a ``from m import x`` also counts ``m.x`` if that is a module)."""
    name = _module_name(file, root)
    package = name if file.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for level, module, names in _import_statements(file.read_text(), str(file), top_level_only):
        if level is None:
            found.update(names)
            continue
        if level:
            base = package.split(".")
            origin = ".".join(base[: len(base) - level + 1] + ([module] if module else []))
        else:
            origin = module
        submodules = {f"{origin}.{alias}" for alias in names if module_file(f"{origin}.{alias}", root)}
        found.update(submodules)
        if len(submodules) < len(names):  # a name defined in the module itself
            found.add(origin)
    return {m for m in found if module_file(m, root) is not None}


def import_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """Every package module and the package modules it imports, those inside functions too.

    An import's parent packages are not edges (Python runs their ``__init__`` first, but that
    is how packages work, not a dependency of the importing module).

    Args:
        root: the package folder (default: this package's).

    Returns:
        module name (dotted, ``bubblerep.`` first) -> the names it imports.
    """
    files = sorted(root.rglob("*.py"))
    return {_module_name(file, root): _imports(file, False, root) - {_module_name(file, root)} for file in files}


def import_cycles(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """The import cycles of ``graph``: its strongly connected components of more than one module.

    Args:
        graph: module -> the modules it imports (:func:`import_graph`).

    Returns:
        each cycle's modules, sorted; empty when the imports form a DAG.
    """
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(module: str) -> None:  # Tarjan's algorithm; the package is a few dozen modules deep at most
        index[module] = low[module] = len(index)
        stack.append(module)
        for target in sorted(graph.get(module, ())):
            if target not in index:
                visit(target)
                low[module] = min(low[module], low[target])
            elif target in stack:
                low[module] = min(low[module], index[target])
        if low[module] == index[module]:
            component = []
            while not component or component[-1] != module:
                component.append(stack.pop())
            if len(component) > 1:
                cycles.append(sorted(component))

    for module in sorted(graph):
        if module not in index:
            visit(module)
    return cycles


def import_closure(*modules: str, shallow: tuple[str, ...] = (), root: Path = ROOT) -> list[Path]:
    """Sorted files of ``modules`` and every package module they import, transitively.

    A module's parent packages count too (their ``__init__`` runs on import). ``root``
    is the package folder (default: this one).
    """
    seen: dict[str, Path] = {}
    todo = list(modules)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        file = module_file(name, root)
        if file is None:
            raise ValueError(f"{name} is not a module of the {PACKAGE} package")
        seen[name] = file
        parents = [".".join(name.split(".")[:i]) for i in range(1, name.count(".") + 1)]
        todo.extend(parents)
        todo.extend(_imports(file, name in shallow or file.name == "__init__.py", root))
    return sorted(seen.values())


def source_hash(*modules: str, shallow: tuple[str, ...] = (), root: Path = ROOT) -> str:
    """Short SHA-256 over the files of :func:`import_closure` (paths and contents)."""
    digest = hashlib.sha256()
    for file in import_closure(*modules, shallow=shallow, root=root):
        digest.update(file.relative_to(root).as_posix().encode())
        digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


def _stage_entries(command: str, modules: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    # the command modules are read shallow: their lazy imports serve several subcommands, and each
    # rule names the library modules its subcommand runs
    shallow = (f"{PACKAGE}.cli.common", f"{PACKAGE}.cli.{command}")
    return (*shallow, *(f"{PACKAGE}.{m}" for m in modules)), shallow


def stage_files(command: str, *modules: str, root: Path = ROOT) -> list[Path]:
    """The files a pipeline stage runs: its command module ``cli/<command>.py`` and ``cli/common.py``
    (module-level imports), and its library ``modules`` (dotted, without ``bubblerep.``) with all
    they import. Another stage's command module is not among them."""
    entries, shallow = _stage_entries(command, modules)
    return import_closure(*entries, shallow=shallow, root=root)


def stage_hash(command: str, *modules: str, root: Path = ROOT) -> str:
    """:func:`source_hash` of :func:`stage_files`: what a rule passes as its ``source`` param."""
    entries, shallow = _stage_entries(command, modules)
    return source_hash(*entries, shallow=shallow, root=root)
