"""The package's modules import one way: no cycle, counting imports inside functions."""

import ast
import pathlib

import pytest

import vehicle_ss as vs

PACKAGE = pathlib.Path(vs.__file__).resolve().parent


def _imports(path):
    """Package modules that ``path`` imports anywhere in its body."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                found.add(node.module.split(".")[0])
            else:
                found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names if a.name.startswith("vehicle_ss."))
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("vehicle_ss."):
            found.add(node.module.split(".")[1])
    return found


def _graph():
    modules = {p.stem: p for p in PACKAGE.glob("*.py") if p.stem not in ("__init__", "__main__")}
    return {name: _imports(path) & set(modules) - {name} for name, path in modules.items()}


def _find_cycle(graph):
    """One import cycle of ``graph`` (module -> imported modules) as a list, or None."""
    state = {}

    def visit(name, path):
        state[name] = "open"
        for target in sorted(graph[name]):
            if state.get(target) == "open":
                return path + [name, target]
            if target not in state:
                cycle = visit(target, path + [name])
                if cycle:
                    return cycle
        state[name] = "done"
        return None

    for name in sorted(graph):
        if name not in state:
            cycle = visit(name, [])
            if cycle:
                return cycle
    return None


@pytest.mark.slow  # over 0.25 s: the full run has it, the quick run leaves it out
def test_there_is_no_import_cycle():
    cycle = _find_cycle(_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_cycle_finder_sees_imports_inside_functions(tmp_path):
    (tmp_path / "a.py").write_text("from . import c\n\ndef f():\n    from .b import g\n")
    (tmp_path / "b.py").write_text("import vehicle_ss.a\n")
    graph = {"a": _imports(tmp_path / "a.py"), "b": _imports(tmp_path / "b.py"), "c": set()}
    assert graph["a"] == {"b", "c"}
    assert _find_cycle(graph) == ["a", "b", "a"]
    assert _find_cycle({"a": {"b"}, "b": set()}) is None


@pytest.mark.slow  # over 0.25 s: the full run has it, the quick run leaves it out
def test_low_level_modules_import_nothing_above_them():
    graph = _graph()
    assert graph["_lti"] == set()
    assert graph["plausibility"] == set()
    assert graph["_validation"] <= {"plausibility"}
    assert graph["_immutable"] == set()
    assert graph["parts"] <= {"_validation", "plausibility"}
    # Mounts, the seat and the axle groups are parts too (docs/model.md sections 19 and 21): the same layer.
    assert graph["mounts"] <= {"parts", "_validation", "plausibility", "_immutable"}
    assert graph["groups"] <= {"parts", "_validation", "plausibility", "_immutable"}
    part_layer = {"parts", "mounts", "groups", "plausibility", "_immutable", "_validation"}
    assert graph["assembly"] <= part_layer
    assert graph["naming"] <= part_layer | {"assembly"}
    assert graph["vehicle"] <= part_layer | {"assembly", "naming"}
    # The two-track road sits with the road models, below every vehicle module (section 15).
    assert graph["wheelpaths"] <= {"_validation", "road"}
    assert graph["road"] <= {"_validation", "_lti", "spectrum", "_immutable"}
    assert graph["spectrum"] <= {"_immutable"}


@pytest.mark.slow  # over 0.25 s: the full run has it, the quick run leaves it out
def test_the_profile_module_runs_no_vehicle():
    # Reading, generating and analysing profiles needs no random-response
    # pipeline; what runs a vehicle over a road lives in comparison.
    assert not graph_reaches("profiles", {"covariance", "sweeps", "_augmented", "friction", "_engine", "timedomain"})


def graph_reaches(start, targets):
    """Whether ``start`` imports any of ``targets``, directly or through other modules."""
    graph, seen, stack = _graph(), set(), [start]
    while stack:
        name = stack.pop()
        for target in graph[name]:
            if target not in seen:
                seen.add(target)
                stack.append(target)
    return bool(seen & targets)


def test_numerical_modules_never_import_matplotlib():
    # Drawing lives in plotting and in the report writer, and only inside
    # their functions (importing the package never imports pyplot: test_plotting).
    for path in PACKAGE.glob("*.py"):
        if path.stem in ("plotting", "report"):
            continue
        assert "matplotlib" not in path.read_text(), path.name
