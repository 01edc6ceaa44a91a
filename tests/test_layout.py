"""The package's shape (docs/architecture.md, "The package"), read from its source: no import
circle (imports inside functions count, those under ``if TYPE_CHECKING:`` do not), no ``_private``
name imported from another package, no comparison with a kind's name outside ``models/`` and
``kinds.py``, and no file over 450 lines."""

from __future__ import annotations

import ast
from pathlib import Path

from swarmsearch import kinds

ROOT = Path(__file__).resolve().parents[1] / "python" / "swarmsearch"
MAX_LINES = 450
KIND_CONSTANTS = ("LANE", "LAND", "DEFAULT_KIND")  # kinds' names for the kinds


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        out[".".join(parts[:-1] if is_pkg else parts)] = (path, is_pkg)
    return out


MODULES = _modules()


def _package(name: str) -> str:
    path, is_pkg = MODULES[name]
    return name if is_pkg else name.rpartition(".")[0]


def _imports(name: str) -> list[tuple[str, list[str]]]:
    """(module imported, names taken) of each import in ``name`` outside ``if TYPE_CHECKING:``."""
    path, is_pkg = MODULES[name]
    found: list[tuple[str, list[str]]] = []

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                for other in child.orelse:
                    visit(other)
                continue
            if isinstance(child, ast.Import):
                found.extend((a.name, []) for a in child.names if a.name.split(".")[0] == "swarmsearch")
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = (name if is_pkg else name.rpartition(".")[0]).split(".")
                    base = base[: len(base) - (child.level - 1)]
                    module = ".".join(base + ([child.module] if child.module else []))
                else:
                    module = child.module or ""
                if module.split(".")[0] == "swarmsearch":
                    for a in child.names:
                        full = f"{module}.{a.name}"
                        found.append((full, []) if full in MODULES else (module, [a.name]))
            visit(child)

    visit(ast.parse(path.read_text(encoding="utf-8")))
    return found


def _closest(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def test_no_import_circle():
    edges = {m: {c for c in (_closest(i) for i, _ in _imports(m)) if c and c != m} for m in MODULES}
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    circles = []

    def walk(m: str, path: list[str]) -> None:
        state[m] = 1
        for n in sorted(edges[m]):
            if state.get(n) == 1:
                circles.append(path[path.index(n):] + [n])
            elif n not in state:
                walk(n, path + [n])
        state[m] = 2

    for m in MODULES:
        if m not in state:
            walk(m, [m])
    assert circles == []


def test_no_private_name_is_imported_from_another_package():
    found = []
    for m in MODULES:
        for module, names in _imports(m):
            target = _closest(module)
            if target is None:
                continue
            theirs = target if MODULES[target][1] else target.rpartition(".")[0]
            for n in names + ([module.rpartition(".")[2]] if not names else []):
                if n.startswith("_") and not n.startswith("__") and theirs != _package(m):
                    found.append(f"{m}: {n} from {module}")
    assert found == []


def test_no_kind_name_is_compared_outside_models_and_kinds():
    names = set(kinds.NAMES)
    found = []
    for m, (path, _) in MODULES.items():
        if m == "swarmsearch.kinds" or m.startswith("swarmsearch.models"):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Compare):
                values = [node.left, *node.comparators]
                if any((isinstance(v, ast.Constant) and v.value in names)
                       or (isinstance(v, ast.Name) and v.id in KIND_CONSTANTS)
                       or (isinstance(v, ast.Attribute) and v.attr in KIND_CONSTANTS) for v in values):
                    found.append(f"{m}:{node.lineno}: {ast.unparse(node)}")
    assert found == []


def test_no_file_is_over_the_line_limit():
    long = [f"{p.name}: {n}" for p, _ in MODULES.values() if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES]
    assert long == []


def test_each_dependency_is_listed_once_and_pinned():
    """pyproject.toml's dependencies: each distribution once, with a lower and an upper bound."""
    import re
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    project = tomllib.loads((ROOT.parents[1] / "pyproject.toml").read_text())["project"]
    lists = {"dependencies": project["dependencies"], **project.get("optional-dependencies", {})}
    for where, deps in lists.items():
        names = [re.match(r"[A-Za-z0-9_.-]+", dep).group(0).lower().replace("_", "-") for dep in deps]
        assert len(names) == len(set(names)), f"{where}: {sorted(n for n in names if names.count(n) > 1)} listed twice"
    for dep in project["dependencies"]:
        spec = dep.split(";")[0]
        assert ">=" in spec and "<" in spec.replace("<=", ""), f"{dep!r} is not pinned as the others are"
