"""The plugin's benchmarks: one package, one entry point, imported by nothing they measure."""

from __future__ import annotations

import ast
import importlib.metadata
from pathlib import Path

import garmentfw_sapien_cloth

from garmentfw.registry import ComponentKind, components

PACKAGE = Path(garmentfw_sapien_cloth.__file__).parent
BENCH = "garmentfw_sapien_cloth.bench"


def _imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def test_nothing_outside_the_bench_package_imports_it():
    outside = [p for p in PACKAGE.rglob("*.py") if "bench" not in p.relative_to(PACKAGE).parts]
    assert len(outside) > 10  # the simulator, its scene, the solver, ...
    offenders = {str(p.relative_to(PACKAGE)): sorted(n for n in _imports(p)
                                                      if n == BENCH or n.startswith(BENCH + "."))
                 for p in outside}
    assert {k: v for k, v in offenders.items() if v} == {}


def test_the_simulator_and_its_benchmarks_register_through_one_entry_point():
    entry_points = [e for e in importlib.metadata.distribution("garmentfw-sapien-cloth").entry_points
                    if e.group == "garmentfw"]
    assert [(e.name, e.value) for e in entry_points] == [("sapien_cloth", "garmentfw_sapien_cloth.plugin")]
    ours = {name: r.factory for name, r in components(ComponentKind.BENCHMARK).items()
            if r.distribution == "garmentfw-sapien-cloth"}
    assert sorted(ours) == ["cloth", "fold", "repeat", "sim", "soak", "unfold"]
    for name, factory in ours.items():
        assert factory.target == f"{BENCH}.{name}:main"
        assert callable(factory.load())
