"""garmentfw's layering: every import between its packages points down (docs/architecture.md)."""

from __future__ import annotations

import ast
from pathlib import Path

import garmentfw

ROOT = Path(garmentfw.__file__).parent

LAYERS = [  # bottom first; a package may import only packages of lower layers
    {"errors", "lazy", "timing"},
    {"__init__", "types", "keys", "validation"},
    {"camera", "core"},
    {"hooks"},
    {"registry"},
    {"garments", "metrics"},
    {"tasks", "rewards", "spatial"},
    {"primitives"},
    {"record", "config"},
    {"folding"},
    {"policies", "export", "keypoints", "realworld"},
    {"rollout"},
    {"learning", "gym"},
    {"valuemaps"},
    {"testing", "bench", "report"},
    {"cli", "builtin"},
]
RANK = {name: level for level, names in enumerate(LAYERS) for name in names}


def _package(path: Path) -> str:
    relative = path.relative_to(ROOT)
    return relative.parts[0] if len(relative.parts) > 1 else relative.stem


def _type_only(tree: ast.Module) -> set[ast.AST]:
    """The import nodes of the root package's ``if TYPE_CHECKING:`` block: its lazy exports
    shown to type checkers, which import nothing at run time."""
    return {child for node in tree.body if isinstance(node, ast.If)
            and getattr(node.test, "id", "") == "TYPE_CHECKING" for child in node.body}


def _imports(path: Path) -> set[str]:
    found = set()
    tree = ast.parse(path.read_text())
    skip = _type_only(tree) if path == ROOT / "__init__.py" else set()
    for node in ast.walk(tree):
        if node in skip:
            continue
        names: list[str] = []
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        for name in names:
            parts = name.split(".")
            if parts[0] == "garmentfw":
                found.add(parts[1] if len(parts) > 1 else "__init__")
    return found


def test_every_package_has_a_layer():
    packages = {_package(p) for p in ROOT.rglob("*.py")}
    assert packages <= set(RANK), sorted(packages - set(RANK))


def test_no_import_points_up_or_sideways():
    upward = []
    for path in sorted(ROOT.rglob("*.py")):
        source = _package(path)
        for target in _imports(path) - {source}:
            if RANK[target] >= RANK[source]:
                upward.append(f"{path.relative_to(ROOT)} imports garmentfw.{target}")
    assert upward == []


def test_the_check_sees_an_upward_import(tmp_path):
    module = tmp_path / "probe.py"
    module.write_text("def f():\n    from garmentfw.rollout import run_episode\n")
    assert _imports(module) == {"rollout"} and RANK["rollout"] > RANK["metrics"]


def test_public_names_are_imported_from_their_package():
    """Outside a package its public names come from the package, not from its modules.

    The built-in registrations import config modules directly (they must stay light), and a
    name shared by a module and its function (``garmentfw.record.recover``) cannot be imported
    from a lazy package.
    """
    import importlib

    deep = []
    for path in sorted(ROOT.rglob("*.py")):
        source = _package(path)
        if source == "builtin":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not (isinstance(node, ast.ImportFrom) and node.level == 0 and node.module):
                continue
            parts = node.module.split(".")
            if parts[0] != "garmentfw" or len(parts) < 3 or parts[1] == source:
                continue
            package = importlib.import_module(".".join(parts[:2]))
            public = set(getattr(package, "__all__", ())) - {parts[2]}
            for alias in node.names:
                if alias.name in public:
                    deep.append(f"{path.relative_to(ROOT)}: {alias.name} from {node.module}")
    assert deep == []


def test_every_lazy_export_is_imported_for_type_checkers():
    """A lazy package's ``__getattr__`` hides its names' types from mypy (they read as Any); an
    ``if TYPE_CHECKING:`` import of each export shows them. Core and first-party plugins."""
    inits = [p for p in [*ROOT.rglob("__init__.py"), *(ROOT.parent / "plugins").rglob("__init__.py")]
             if "lazy_exports(" in p.read_text()]
    assert len(inits) >= 10
    missing = []
    for path in inits:
        tree = ast.parse(path.read_text())
        exports: dict[str, str] = {}
        typed: set[str] = set()
        for node in tree.body:
            if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "_EXPORTS" for t in node.targets):
                exports = ast.literal_eval(node.value)
            if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING":
                typed |= {a.asname or a.name for n in node.body if isinstance(n, ast.ImportFrom)
                          for a in n.names}
        missing += [f"{path}: {name}" for name in sorted(set(exports) - typed)]
    assert missing == []
