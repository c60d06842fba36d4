"""Builds the controller side of a run (estimator + controller) from names and data.

ControlOptions holds every controller-side choice; its defaults are the project's
(README "Choices"), and config/controller.yaml / the ROS parameters override them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import yaml

from rmfc_ros.core.control.base import CONTROLLERS, GAINS, gains_from_dict
from rmfc_ros.core.estimation.estimator import DisturbanceEstimator
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.paths import config_dir
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive

DEFAULT_ESTIMATOR = {"rmfc": "aligned", "mfc": "mfc", "bs": None}


@dataclass
class ControlOptions:
    """controller: rmfc | mfc | bs. estimator_mode: None = the controller's default
    (rmfc: aligned, mfc: mfc). window_position, window_attitude: differentiator
    samples (odd) for the two row groups of the estimator. command_filter_wn:
    [rad/s] of the reference-angle filter, 0 = finite differences. max_tilt [rad]."""

    controller: str = "rmfc"
    estimator_mode: str | None = None
    window_position: int = 31
    window_attitude: int = 11
    feedforward: bool = True
    command_filter_wn: float = 60.0
    max_tilt: float = math.radians(60.0)
    Ts: float = 0.01

    def __post_init__(self):
        if self.controller not in CONTROLLERS:
            raise ConfigError(f"controller must be one of {sorted(CONTROLLERS)}, got {self.controller!r}")
        if self.estimator_mode in ("", "default"):
            self.estimator_mode = None
        if self.estimator_mode is None:
            self.estimator_mode = DEFAULT_ESTIMATOR[self.controller]
        elif self.controller == "bs":
            raise ConfigError("backstepping uses no estimator; leave estimator_mode unset")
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


def load_gains(controller: str, path: str | Path | None = None):
    """The gains of a controller from a YAML mapping (default config/gains/<controller>.yaml;
    a missing default file gives the built-in defaults)."""
    cls = GAINS[controller]
    p = Path(path) if path else gains_path(controller)
    if not p.is_file():
        if path:
            raise ConfigError(f"gains file {p} does not exist")
        return cls()
    try:
        data = yaml.safe_load(p.read_text()) or {}
    except yaml.YAMLError as e:
        raise ConfigError(f"gains file {p} is not valid YAML: {e}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"gains file {p} must hold a mapping")
    return gains_from_dict(cls, data.get(controller, data))


def make_controller(model: NominalModel, opts: ControlOptions, gains=None):
    cls = CONTROLLERS[opts.controller]
    gains = gains if gains is not None else load_gains(opts.controller)
    kw = dict(Ts=opts.Ts, feedforward=opts.feedforward,
              command_filter_wn=opts.command_filter_wn, max_tilt=opts.max_tilt)
    if opts.estimator_mode is not None:
        kw["estimator_mode"] = opts.estimator_mode
    return cls(model, gains, **kw)


def make_estimator(model: NominalModel, opts: ControlOptions, controller):
    """The estimator that goes with the controller (None for BS)."""
    if opts.estimator_mode is None:
        return None
    kappa = getattr(controller.gains, "kappa", 0.0)
    alpha = getattr(controller, "alpha", None)
    return DisturbanceEstimator(model, opts.Ts, (opts.window_position, opts.window_attitude),
                                opts.estimator_mode,
                                kappa=kappa, alpha=alpha)
