# Copyright 2026 rmfc_ros maintainers
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.
"""The package's shape, enforced: imports go one way through the layers
(docs/architecture.md), no module cycle, imports at module top unless a dependency is
optional, the core and the bag and scoring tools free of rclpy, and the ROS layer in
small pieces (a class at most 250 lines, a function at most 60)."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

from rmfc_ros.stack.dependencies import EXPERIMENTS

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("rmfc_ros", "sim_node")
# lowest first: a module may import its own layer and the ones before it
LAYERS = (("core", ("rmfc_ros.core", "rmfc_ros")), ("plant", ("rmfc_ros.plant",)), ("bag", ("rmfc_ros.bag",)),
          ("ros runtime", ("rmfc_ros.ros",)), ("nodes", ("rmfc_ros.ros.nodes", "sim_node")),
          ("stack", ("rmfc_ros.stack",)), ("experiments", ("rmfc_ros.experiments",)), ("api", ("rmfc_ros.api",)),
          ("cli", ("rmfc_ros.cli",)))
# what a function may import where it is used: dependencies a user may lack (the experiments
# extra, tf2_msgs, a ROS install's ament index, rclpy's experimental executor)
OPTIONAL = (*(d.module for d in EXPERIMENTS), "dask", "tf2_msgs", "ament_index_python", "rclpy.experimental")
DEFERRED = "# deferred:"     # an import kept out of the module top on purpose, saying why
SMALL = ("sim_node", "rmfc_ros/plant", "rmfc_ros/ros", "rmfc_ros/stack")
MAX_CLASS, MAX_FUNCTION = 250, 60


def modules(root: Path = REPO, packages=PACKAGES) -> dict:
    """module name -> path of every .py file of the packages."""
    out = {}
    for pkg in packages:
        for p in sorted((root / pkg).rglob("*.py")):
            parts = p.relative_to(root).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    return out


def imports(path: Path, name: str, known) -> list[tuple[str, int, bool, str]]:
    """(imported project module, line, at module top, the line's text) of a file."""
    src = path.read_text()
    tree, lines = ast.parse(src), src.splitlines()
    top = {id(n) for n in tree.body}
    top |= {id(m) for n in tree.body if isinstance(n, (ast.If, ast.Try)) for m in n.body}
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            out.append((t, node.lineno, id(node) in top, lines[node.lineno - 1]))
    return [(t, ln, top, text) for t, ln, top, text in out if t in known or not t.startswith(PACKAGES)]


def layer(module: str) -> int:
    best = None
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and (best is None or len(p) > best[1]):
                best = (i, len(p))
    return best[0]


def violations(root: Path = REPO, packages=PACKAGES) -> dict:
    """{"upward": [...], "cycles": [...], "inner": [...]}: what breaks the rules, as text."""
    mods = modules(root, packages)
    graph, upward, inner = {m: set() for m in mods}, [], []
    for m, path in mods.items():
        for target, line, top, text in imports(path, m, mods):
            where = f"{path.relative_to(root)}:{line}"
            if target in mods:
                graph[m].add(target)
                if layer(target) > layer(m):
                    upward.append(f"{where}: {m} ({LAYERS[layer(m)][0]}) imports {target} "
                                  f"({LAYERS[layer(target)][0]})")
            if not top and not target.startswith(OPTIONAL) and DEFERRED not in text:
                inner.append(f"{where}: {text.strip()}")
    return {"upward": upward, "cycles": _cycles(graph), "inner": sorted(set(inner))}


def _cycles(graph: dict) -> list[str]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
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
                out.append(" <-> ".join(sorted(comp)))
    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_imports_go_down_the_layers_without_cycles():
    found = violations()
    assert not found["upward"], "\n".join(found["upward"])
    assert not found["cycles"], "\n".join(found["cycles"])


def test_imports_are_at_module_top_unless_optional():
    found = violations()["inner"]
    assert not found, "\n".join(found)


def test_the_check_finds_an_upward_import_a_cycle_and_an_inner_import(tmp_path):
    """The rules above can fail: a planted tree breaks each of them."""
    core, exp = tmp_path / "rmfc_ros" / "core", tmp_path / "rmfc_ros" / "experiments"
    for d in (core, exp):
        d.mkdir(parents=True)
        (d / "__init__.py").write_text("")
    (tmp_path / "rmfc_ros" / "__init__.py").write_text("")
    (core / "a.py").write_text("from rmfc_ros.experiments import b\n")
    (exp / "b.py").write_text("import rmfc_ros.core.a\n\n\ndef f():\n    import rmfc_ros.core.a\n")
    found = violations(tmp_path, ("rmfc_ros",))
    assert found["upward"] and "rmfc_ros.core.a (core) imports rmfc_ros.experiments" in found["upward"][0]
    assert found["cycles"] == ["rmfc_ros.core.a <-> rmfc_ros.experiments.b"]
    assert found["inner"] == ["rmfc_ros/experiments/b.py:5: import rmfc_ros.core.a"]


@pytest.mark.parametrize("module", ["rmfc_ros.core.flight", "rmfc_ros.core.control.factory", "rmfc_ros.bag.mcap_io",
                                    "rmfc_ros.experiments.score", "rmfc_ros.experiments.closed_loop",
                                    "rmfc_ros.experiments.batch", "rmfc_ros.experiments.runs",
                                    "rmfc_ros.experiments.table_run", "rmfc_ros.experiments.tuning",
                                    "rmfc_ros.experiments.sweep", "rmfc_ros.experiments.plots", "rmfc_ros.cli.commands",
                                    "sim_node.supervisor", "sim_node.stepping", "rmfc_ros.stack.nodes",
                                    "rmfc_ros.plant.simulator", "rmfc_ros.plant.paper_batch"])
def test_the_core_the_bag_tools_and_the_headless_route_import_no_rclpy(module):
    """A user without ROS flies, tunes, sweeps and scores (only the ROS route needs rclpy)."""
    code = f"import sys, {module}; print(sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", f"{module} imports {out.strip()}"


@pytest.mark.parametrize("module", ["sim_node.plant_node", "rmfc_ros.ros.nodes.recorder_node",
                                    "rmfc_ros.ros.nodes.trajectory_node", "rmfc_ros.ros.nodes.viz_node"])
def test_nodes_without_a_law_start_without_the_laws(module):
    """The control laws bring scipy.linalg (0.4 s); a node that runs none does not wait for
    it at start-up (measured: 1 s more per node put the plant's discovery 3 s late)."""
    code = f"import sys, {module}; print(sorted(m for m in ('scipy.signal', 'scipy.interpolate', " \
           "'rmfc_ros.core.control.factory') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", f"{module} imports {out.strip()}"


@pytest.mark.parametrize("module", ["rmfc_ros.ros.nodes.controller_node", "rmfc_ros.ros.nodes.estimator_node",
                                    "rmfc_ros.cli.commands"])
def test_the_law_nodes_and_the_command_line_start_without_scipy_signal(module):
    """The differentiator's weights are in closed form: scipy.signal's import (about 1 s)
    would be paid by every controller and estimator process and every `rmfc` command."""
    code = f"import sys, {module}; print('scipy.signal' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False", f"{module} imports scipy.signal"


def test_the_node_registry_needs_only_the_standard_library():
    """setup.py reads it before anything is installed."""
    tree = ast.parse((REPO / "rmfc_ros" / "stack" / "nodes.py").read_text())
    names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert names <= set(sys.stdlib_module_names) | {"__future__"}, names


def _pieces():
    for d in SMALL:
        for p in sorted((REPO / d).rglob("*.py")):
            for node in ast.walk(ast.parse(p.read_text())):
                if isinstance(node, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
                    yield p.relative_to(REPO), node, node.end_lineno - node.lineno + 1


def test_the_ros_layer_is_small_pieces():
    big = [f"{p}:{n.lineno} {type(n).__name__} {n.name}: {size} lines" for p, n, size in _pieces()
           if size > (MAX_CLASS if isinstance(n, ast.ClassDef) else MAX_FUNCTION)]
    assert not big, "\n".join(big)


def test_no_source_file_points_outside_the_repository():
    """Every docs/ path a file cites exists; no package source cites the workspace's shared/
    (the tests use its ROS 2 tools and reference bags, as a ROS install's would be used)."""
    bad = []
    for p in sorted(REPO.glob("**/*.py")):
        if ".venv" in p.parts or "build" in p.parts or p.name == Path(__file__).name:
            continue
        text = p.read_text()
        for word in text.replace("(", " ").replace(")", " ").replace(",", " ").split():
            word = word.strip("`'\".:;").removesuffix("'s")
            if word.startswith("docs/") and not (REPO / word.split("#")[0]).exists():
                bad.append(f"{p.relative_to(REPO)}: {word}")
        for outside in ("shared/", "DESIGN.md", " READING.md"):
            if outside in text and p.relative_to(REPO).parts[0] in PACKAGES + ("launch",):
                bad.append(f"{p.relative_to(REPO)}: cites {outside.strip()}")
    assert not bad, "\n".join(bad)
