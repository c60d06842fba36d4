"""Scenarios as data (config/scenarios/*.yaml), READING.md "Scenarios".

A scenario says what differs from the ideal flight: the flying mass (payload), the
controller's model error (uncertainty: the controller's inertia = factor x true), sensor
noise (eq. 37) and wind (eq. 38). The plant side and the controller side each read the
part that is theirs.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from rmfc_ros.core.model import ModelParams
from rmfc_ros.core.paths import config_dir
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive

SCENARIOS = ("basic", "uncertainty", "payload", "noise", "wind")


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str = ""
    payload_mass_factor: float = 1.0      # flying mass / vehicle mass
    model_inertia_factor: float = 1.0     # controller's inertia / true inertia
    model_mass_factor: float = 1.0        # controller's mass / vehicle mass
    noise_amplitude: float = 0.0          # Nc of eq. (37) [m and rad]
    noise_seed: int = 0
    wind: dict | None = field(default=None)   # WindGust keyword arguments, or None

    def __post_init__(self):
        require_positive("payload_mass_factor", self.payload_mass_factor)
        require_positive("model_inertia_factor", self.model_inertia_factor)
        require_positive("model_mass_factor", self.model_mass_factor)
        require_nonnegative("noise_amplitude", self.noise_amplitude)

    def controller_model(self, vehicle: ModelParams = ModelParams()) -> ModelParams:
        """The nominal model the controller and estimator use in this scenario."""
        return vehicle.scaled(self.model_mass_factor, self.model_inertia_factor)

    def with_seed(self, seed: int) -> "Scenario":
        return Scenario(**{**self.__dict__, "noise_seed": int(seed)})


def scenario_path(name_or_path: str) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        return p
    return config_dir() / "scenarios" / f"{name_or_path}.yaml"


def available_scenarios() -> list[str]:
    return sorted(p.stem for p in (config_dir() / "scenarios").glob("*.yaml"))


def load_scenario(name_or_path: str) -> Scenario:
    """A scenario by name (config/scenarios/<name>.yaml) or by the path of a YAML file."""
    path = scenario_path(name_or_path)
    if not path.is_file():
        raise ConfigError(f"unknown scenario {name_or_path!r}: no file {path} "
                          f"(available: {', '.join(available_scenarios())})")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as e:
        raise ConfigError(f"scenario file {path} is not valid YAML: {e}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"scenario file {path} must hold a mapping")
    data.setdefault("name", path.stem)
    try:
        return Scenario(**data)
    except TypeError as e:
        raise ConfigError(f"scenario file {path}: {e}") from None
