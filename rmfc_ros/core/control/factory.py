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
"""The controller registry, and the controller side of a run (estimator + controller)
built from names and data.

controllers(): name -> ControllerSpec, from the modules of rmfc_ros.core.control.laws.
ControlOptions holds every controller-side choice; its defaults are the project's one
source of them (README "Choices"): the nodes declare their parameters from it.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, InitVar, dataclass, fields, is_dataclass
from functools import lru_cache
from pathlib import Path

from rmfc_ros.core.control import DEFAULT_CONTROLLER, laws
from rmfc_ros.core.control.base import CascadeController, Controller, ControllerSpec, gains_from_dict
from rmfc_ros.core.estimation.estimator import DisturbanceEstimator
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.registry import discover
from rmfc_ros.core.validation import ConfigError, losses, require_nonnegative, require_positive


def check_spec(spec: ControllerSpec, where: str) -> None:
    """A law module's SPEC against the controller contract (docs/templates/
    controller_template.py): cls a Controller that implements compute (a cascade: its
    position and attitude laws), gains a dataclass whose every field has a default (the
    law flies without a gains file), tuned a subset of the gains fields."""
    if not (isinstance(spec.cls, type) and issubclass(spec.cls, Controller)):
        raise ConfigError(f"{where}: SPEC {spec.name!r}: cls must be a Controller (control.base), got {spec.cls!r}")
    need = ("position_law", "attitude_law") if issubclass(spec.cls, CascadeController) else ("compute",)
    base = CascadeController if issubclass(spec.cls, CascadeController) else Controller
    missing = [m for m in need if getattr(spec.cls, m) is getattr(base, m)]
    if missing:
        raise ConfigError(f"{where}: controller {spec.cls.__name__} does not implement {', '.join(missing)} "
                          "(docs/templates/controller_template.py)")
    if not is_dataclass(spec.gains):
        raise ConfigError(f"{where}: SPEC {spec.name!r}: gains must be a dataclass, got {spec.gains!r}")
    bare = [f.name for f in fields(spec.gains) if f.default is MISSING and f.default_factory is MISSING]
    if bare:
        raise ConfigError(f"{where}: gains {spec.gains.__name__} field {bare[0]!r} has no default")
    unknown = sorted(set(spec.tuned) - {f.name for f in fields(spec.gains)})
    if unknown:
        raise ConfigError(f"{where}: SPEC {spec.name!r} tunes {unknown[0]!r}, not a field of {spec.gains.__name__}")


@lru_cache(maxsize=1)
def controllers() -> dict[str, ControllerSpec]:
    """name -> ControllerSpec of every law module in rmfc_ros.core.control.laws, each
    checked (check_spec)."""
    def pick(mod):
        spec = getattr(mod, "SPEC", None)
        return [(spec.name, spec)] if isinstance(spec, ControllerSpec) else []
    return discover(laws, pick, check_spec)


def controller_spec(name: str) -> ControllerSpec:
    reg = controllers()
    if name not in reg:
        raise ConfigError(f"unknown controller {name!r} (available: {', '.join(reg)})")
    return reg[name]


# Every controller-side setting and its built-in value; the gains file a flight uses (the
# one given, else config/gains/<controller>.yaml) may set its own under `options:` (the
# command filter, the estimator windows ... belong to the gains they were chosen with), and
# an explicit value overrides both. A given file without `options` takes the built-in
# values, not the default file's.
BUILTIN_OPTIONS = {"window_position": 31, "window_attitude": 11, "feedforward": True,
                   "command_filter_wn": 60.0, "max_tilt": math.radians(60.0), "Ts": 0.01}


def file_options(controller: str, path: str | Path | None = None) -> tuple:
    """(key, value) pairs of a gains file's `options` mapping, checked: the file at `path`,
    else config/gains/<controller>.yaml (a missing default file has none)."""
    p = Path(path) if path else gains_path(controller)
    return _file_options(str(p), p.is_file() and p.stat().st_mtime_ns, bool(path))


@lru_cache(maxsize=64)
def _file_options(path: str, mtime, given: bool) -> tuple:
    p = Path(path)
    if mtime is False:
        if given:
            raise ConfigError(f"gains file {p} does not exist")
        return ()
    opts = read_mapping(p, "gains file").get("options") or {}
    if not isinstance(opts, dict):
        raise ConfigError(f"gains file {p}: `options` must be a mapping")
    unknown = sorted(set(opts) - set(BUILTIN_OPTIONS))
    if unknown:
        raise ConfigError(f"gains file {p}: unknown option {unknown[0]!r}; expected one of {list(BUILTIN_OPTIONS)}")
    return tuple(opts.items())


@dataclass
class ControlOptions:
    """controller: a registered name (controllers()). estimator_mode: None = the
    controller's default (its spec's first mode), none for a law without one.
    window_position, window_attitude: differentiator samples (odd) for the two row
    groups of the estimator. command_filter_wn: [rad/s] of the reference-angle filter,
    0 = finite differences. max_tilt [rad]. Ts [s]. A None: the `options` of gains_file
    (init only; None = config/gains/<controller>.yaml), else BUILTIN_OPTIONS."""

    controller: str = DEFAULT_CONTROLLER
    gains_file: InitVar[str | None] = None
    estimator_mode: str | None = None
    window_position: int | None = None
    window_attitude: int | None = None
    feedforward: bool | None = None
    command_filter_wn: float | None = None
    max_tilt: float | None = None
    Ts: float | None = None

    def __post_init__(self, gains_file):
        modes = controller_spec(self.controller).estimator_modes
        chosen = dict(file_options(self.controller, gains_file))
        for k, v in BUILTIN_OPTIONS.items():
            if getattr(self, k) is None:
                setattr(self, k, type(v)(chosen.get(k, v)))
        if self.estimator_mode in ("", "default"):
            self.estimator_mode = None
        if self.estimator_mode is None:
            self.estimator_mode = modes[0] if modes else None
        elif not modes:
            raise ConfigError(f"{self.controller} uses no estimator; leave estimator_mode unset")
        elif self.estimator_mode not in modes:
            raise ConfigError(f"{self.controller}'s estimator mode is one of {modes}, got {self.estimator_mode!r}")
        require_positive("Ts", self.Ts)
        require_nonnegative("command_filter_wn", self.command_filter_wn)

    @classmethod
    def from_dict(cls, d: dict) -> "ControlOptions":
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise ConfigError(f"unknown control options {sorted(unknown)}; expected {sorted(names)}")
        return cls(**d)


def gains_path(controller: str) -> Path:
    return config_dir() / "gains" / f"{controller}.yaml"


def file_loses(controller: str) -> tuple:
    """((vehicle, case, why), ...) of config/gains/<controller>.yaml's `loses:` (vehicle ->
    {case: why}, cases as in Vehicle.loses): where a law's default gains lose on a vehicle
    that came before it, so that a new law is its own files; a vehicle's own losses are in
    its file."""
    p = gains_path(controller)
    return losses(read_mapping(p, "gains file").get("loses") or {}, str(p), "vehicle") if p.is_file() else ()


def load_gains(controller: str, path: str | Path | None = None):
    """The gains of a controller from a YAML mapping (default config/gains/<controller>.yaml;
    a missing default file gives the built-in defaults)."""
    cls = controller_spec(controller).gains
    p = Path(path) if path else gains_path(controller)
    if not p.is_file():
        if path:
            raise ConfigError(f"gains file {p} does not exist")
        return cls()
    data = read_mapping(p, "gains file")
    return gains_from_dict(cls, data.get(controller, data))


def make_controller(model: NominalModel, opts: ControlOptions, gains=None, batch: int | None = None):
    cls = controller_spec(opts.controller).cls
    gains = gains if gains is not None else load_gains(opts.controller)
    return cls(model, gains, Ts=opts.Ts, feedforward=opts.feedforward,
               command_filter_wn=opts.command_filter_wn, max_tilt=opts.max_tilt,
               estimator_mode=opts.estimator_mode, batch=batch)


def make_estimator(model: NominalModel, opts: ControlOptions, controller, batch: int | None = None):
    """The estimator that goes with the controller (None for a law without one)."""
    if opts.estimator_mode is None:
        return None
    kappa = getattr(controller.gains, "kappa", 0.0)
    alpha = getattr(controller, "alpha", None)
    return DisturbanceEstimator(model, opts.Ts, (opts.window_position, opts.window_attitude),
                                opts.estimator_mode,
                                kappa=kappa, alpha=alpha, batch=batch)
