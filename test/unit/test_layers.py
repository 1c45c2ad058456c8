"""The package's layers: every import points down.

From the bottom: the gripper's mechanism and its numbers, the model (geometry, URDF,
sensors, the mounts' and the arm's descriptions), the scenes and the mounts (what
surrounds and what carries the gripper; neither knows the other), the engines, the
orchestration (controller, simulation, the trial protocol), and on top the programs
(comparison, learning, the ROS shell, the command line), none of which imports another.
A module may import its own package and any level below its own, nothing beside or
above it; imports inside functions count too.
"""
import ast
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "src" / "sake_sim"

#: Bottom first; the packages on one level are siblings.
LEVELS = (
    ("gripper",),
    ("model",),
    ("scenes", "mounts"),
    ("backends",),
    ("orchestration",),
    ("compare", "learn", "ros", "run"),
)
LEVEL = {pkg: i for i, level in enumerate(LEVELS) for pkg in level}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts == ("__init__",):
            continue
        yield path, parts


def _imported_packages(path, parts):
    """The sake_sim packages ``path`` imports (the first name under sake_sim)."""
    here = ("sake_sim",) + parts[:-1]  # the package a relative import starts from
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - node.level + 1]
                names = [".".join(base + ((node.module,) if node.module else ()))]
            else:
                names = [node.module or ""]
            if names == ["sake_sim"]:  # from sake_sim import backends, mounts
                names = ["sake_sim." + a.name for a in node.names]
        else:
            continue
        for name in names:
            bits = name.split(".")
            if bits[0] == "sake_sim" and len(bits) > 1:
                yield node.lineno, bits[1]


def _violations():
    found = []
    for path, parts in _modules():
        own = parts[0]
        for line, pkg in _imported_packages(path, parts):
            if pkg == own:
                continue
            if pkg not in LEVEL or own not in LEVEL:
                found.append("%s:%d imports %s (a package outside LEVELS)" % (path.name, line, pkg))
            elif LEVEL[pkg] >= LEVEL[own]:
                found.append("%s:%d: %s (level %d) imports %s (level %d)" % (
                    "/".join(parts), line, own, LEVEL[own], pkg, LEVEL[pkg]))
    return found


def test_every_package_has_a_level():
    packages = {p.name if p.is_dir() else p.stem for p in PACKAGE.iterdir()
                if not p.name.startswith(("_", ".")) and (p.is_dir() or p.suffix == ".py")}
    assert packages == set(LEVEL)


def test_every_import_points_down():
    assert _violations() == []


@pytest.mark.parametrize("source, expected", [
    ("from sake_sim.ros import node\n", "ros"),
    ("from sake_sim import orchestration\n", "orchestration"),
    ("def f():\n    import sake_sim.compare.cli\n", "compare"),
])
def test_the_rule_sees_upward_imports(tmp_path, source, expected):
    """The checker itself: an upward import, at module level or inside a function, is seen."""
    path = tmp_path / "servo.py"
    path.write_text(source)
    assert [pkg for _, pkg in _imported_packages(path, ("gripper", "servo"))] == [expected]


#: The longest function the engines and the ROS shell may hold, lines (a screenful).
LONGEST_FUNCTION = 60


@pytest.mark.parametrize("folder", ["backends", "ros"])
def test_the_engines_and_the_node_are_made_of_short_functions(folder):
    long = []
    for path in sorted((PACKAGE / folder).glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > LONGEST_FUNCTION:
                    long.append("%s:%d %s (%d lines)" % (path.name, node.lineno, node.name, lines))
    assert long == []
