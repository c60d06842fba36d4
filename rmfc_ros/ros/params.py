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
"""Node parameters from one declarative spec per node.

A node's PARAMS is a tuple of Param: name, default (its type is the parameter's),
description, range or choices, and whether it is live (applied from the next sample) or
fixed for the run. From it come the declarations with descriptors and ranges
(declare_params), the set_parameters policy (live_parameters: a live parameter needs a
setter, every other is refused), config/<node>.yaml and the README's parameter table
(rmfc_ros.stack.paramdocs, checked by test_params.py).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
from types import SimpleNamespace

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from rmfc_ros.core.safety import Limits
from rmfc_ros.core.timebase import MAX_PRIORITY
from rmfc_ros.ros.messages import Frames

# Strings and arrays a parameter may hold: a path or a name, never a payload.
MAX_PARAMETER_LENGTH = 4096
_KINDS = {bool: "true or false", int: "an integer", float: "a floating-point number (write 20.0, not 20)",
          str: "a string"}


@dataclass(frozen=True)
class Param:
    """One parameter of a node: name, default (bool, int, float or str: the type),
    description (with its unit), range (lo, hi) for numbers or choices, live. registry:
    the `rmfc list` heading its choices come from, when a plug-in's file adds to them: the
    generated files then name the registry, not its entries, so a new law is its own file."""

    name: str
    default: bool | int | float | str
    description: str
    range: tuple | None = None
    choices: tuple | None = None
    live: bool = False
    registry: str = ""

    def descriptor(self) -> ParameterDescriptor:
        d = ParameterDescriptor(description=self.description + (f" (one of {self.choices})" if self.choices else ""))
        if self.range is not None and not isinstance(self.default, bool):
            lo, hi = self.range
            if isinstance(self.default, int):
                d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=0)]
            else:
                d.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)]
        return d

    def refuse(self, value) -> str | None:
        """Why `value` cannot be this parameter's (type, range, choices, length), or None:
        what rclpy's declaration and check() together refuse, for a params file read
        before any node starts."""
        kind = type(self.default)
        if type(value) is not kind:
            return f"{self.name} must be {_KINDS[kind]}, got {value!r}"
        if self.range is not None and kind in (int, float):
            lo, hi = self.range
            if not lo <= value <= hi:       # NaN fails both comparisons
                return f"{self.name} must be in [{lo}, {hi}], got {value!r}"
        return self.check(value)

    def check(self, value) -> str | None:
        """Why `value` is refused (choices, length), or None; rclpy checks type and range."""
        if self.choices is not None and value not in self.choices:
            return f"{self.name}={value!r} must be one of {self.choices}"
        if isinstance(value, (str, bytes, list, tuple)) and len(value) > MAX_PARAMETER_LENGTH:
            return f"{self.name} is {len(value)} characters long, at most {MAX_PARAMETER_LENGTH}"
        return None


def declare(node, p: Param, default=None):
    """Declare one Param (with `default` instead of its own, if given) and return its value;
    ValueError in one line for a value of the wrong type, out of range or not a choice."""
    try:
        # a managed node declares again on its next configure: the value set meanwhile counts
        value = (node.get_parameter(p.name) if node.has_parameter(p.name) else
                 node.declare_parameter(p.name, p.default if default is None else default, p.descriptor())).value
    except InvalidParameterValueException as e:
        raise ValueError(f"parameter {p.name}: {e}") from None
    except InvalidParameterTypeException:
        raise ValueError(f"parameter {p.name} must be {_KINDS[type(p.default)]}") from None
    why = p.check(value)
    if why:
        raise ValueError(f"parameter {why}")
    return value


def declare_params(node, spec: tuple, defaults: dict | None = None) -> SimpleNamespace:
    """Declare every Param of `spec`; their values as attributes (dots in names become _)."""
    defaults = defaults or {}
    return SimpleNamespace(**{p.name.replace(".", "_"): declare(node, p, defaults.get(p.name)) for p in spec})


def live_parameters(node, spec: tuple, setters: dict, unlocked=None) -> None:
    """Make a node's parameters act or refuse: a live Param is applied from the next sample
    by its setter(value); every other is fixed for the run and a set_parameters call on it
    is refused with that reason, unless unlocked() says the node reads them later (a
    managed node before configure). Strings and arrays longer than MAX_PARAMETER_LENGTH
    and values outside `choices` are refused whatever the name; ranges are rclpy's. Every
    Param of `spec` the node has not declared yet is declared first."""
    by_name = {p.name: p for p in spec}
    for p in spec:      # what the node reads later (run_node: REALTIME_PARAMS) exists before the policy
        declare(node, p)
    live = {p.name for p in spec if p.live}
    if set(setters) != live:
        raise RuntimeError(f"{node.get_name()}: live parameters {sorted(live)} but setters for {sorted(setters)}")

    def cb(params):
        for p in params:
            v = p.value
            if isinstance(v, (str, bytes, list, tuple)) and len(v) > MAX_PARAMETER_LENGTH:
                return SetParametersResult(successful=False, reason=f"{p.name}: longer than {MAX_PARAMETER_LENGTH}")
            if p.name == "use_sim_time" or p.name.startswith("qos_overrides."):
                continue        # rclpy's own: the time source's, and read-only QoS overrides
            if p.name not in setters and not (unlocked and unlocked()):
                return SetParametersResult(successful=False, reason=f"{p.name} is fixed for the "
                                           "run: restart the node (or clean a managed one up) to change it")
            why = by_name[p.name].check(v) if p.name in by_name else None
            if why:
                return SetParametersResult(successful=False, reason=why)
        for p in params:
            if p.name in setters:
                setters[p.name](p.value)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(cb)


# ---- specs shared by several nodes -------------------------------------------------------
FRAME_PARAMS = (Param("frame_prefix", "", "prefix of the frame ids (odom, base_link), e.g. uav1/ in a fleet; "
                      "the same on every node of a vehicle"),)
# the nodes that serve a flight (trajectory, controller, estimator, viz) end with it in a launch
END_PARAMS = (Param("stop_with_plant", False, "exit once this vehicle's plant_node has put the run's outcome on "
                    "diagnostics (the launch files set it)"),)

# every node: how its process is scheduled (rmfc_ros.ros.realtime applies it in run_node)
REALTIME_PARAMS = (
    Param("realtime_priority", 0, "SCHED_FIFO priority of every thread of the node's process (0 = normal "
          "scheduling); refused by the OS: one line, and the node runs at normal priority", (0, MAX_PRIORITY)),
    Param("lock_memory", True, "with realtime_priority: lock the process's memory (mlockall), so that no "
          "page fault stalls a period"),
    Param("cpus", "", "CPU affinity of the node's process: comma-separated CPU numbers (e.g. 1 or 0,1); "
          "empty = any"),
)


# the input/output gates' bounds (rmfc_ros.core.safety.Limits), one live parameter per field
LIMIT_PARAMS = tuple(Param(f"limits.{f.name}", float(f.default), f"gate bound: {f.metadata['doc']}",
                           (1e-6, 1e12), live=True) for f in fields(Limits))


def fixed(spec: tuple) -> tuple:
    """The same parameters, none of them live (a node that reads them once)."""
    return tuple(replace(p, live=False) for p in spec)


def frames_from_params(node) -> Frames:
    """The vehicle's frame ids (messages.Frames) from `frame_prefix`."""
    prefix = declare(node, FRAME_PARAMS[0])
    if prefix and not prefix.endswith("/"):
        raise ValueError(f"parameter frame_prefix={prefix!r} must end with '/' (e.g. uav1/)")
    return Frames(prefix)


def limits_from_params(node) -> tuple[Limits, dict]:
    """(Limits, their live setters) from the LIMIT_PARAMS."""
    lim = Limits(**{p.name.split(".", 1)[1]: declare(node, p) for p in LIMIT_PARAMS})
    setters = {p.name: (lambda k: lambda v: setattr(lim, k, float(v)))(p.name.split(".", 1)[1])
               for p in LIMIT_PARAMS}
    return lim, setters
