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
"""One way plug-ins are found: each kind's package is read module by module, and every
entry is checked against its kind's contract when it is found, so a broken file is one
line naming it and what it lacks, not a traceback later in a flight.

    found = discover(package, pick, check)   # name -> entry

pick(module) -> [(name, entry), ...] of one module; check(entry, where) raises a
ConfigError naming `where` (the module's file). The kinds (rmfc list): controllers
(control.factory.controllers, a module's SPEC), trajectories (trajectories.kinds, a
class with KIND), disturbances (disturbances.registry, a class with KEY), vehicles
(vehicles.available_vehicles, a YAML each), scenarios (scenario.available_scenarios),
plants (rmfc_ros.plant.BODIES) and nodes (rmfc_ros.stack.nodes.NODES).
"""
from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from types import ModuleType

from rmfc_ros.core.validation import ConfigError


def discover(package: ModuleType, pick: Callable[[ModuleType], list], check: Callable[[object, str], None]) -> dict:
    """{name: entry} of every module of `package` (those named _* excepted), each entry
    checked; a module that does not import, or two entries of one name, is a ConfigError
    naming the file."""
    found, where = {}, {}
    for m in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if m.name.startswith("_"):
            continue
        path = f"{package.__path__[0]}/{m.name}.py"
        try:
            mod = importlib.import_module(f"{package.__name__}.{m.name}")
        except ConfigError:
            raise
        except Exception as e:  # noqa: BLE001 -- a plug-in's own error, said in one line with its file
            line = getattr(e, "lineno", None)
            raise ConfigError(f"{path}{f':{line}' if line else ''}: cannot be imported: "
                              f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}") from None
        for name, entry in pick(mod):
            check(entry, path)
            if name in found:
                raise ConfigError(f"{path}: {name!r} is registered by {where[name]} already")
            found[name], where[name] = entry, path
    return found


def defined_here(mod: ModuleType, test: Callable[[object], bool]) -> list:
    """The classes a module defines itself (not imports) that pass `test`."""
    return [o for o in vars(mod).values() if isinstance(o, type) and o.__module__ == mod.__name__ and test(o)]
