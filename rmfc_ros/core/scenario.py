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
"""Scenarios as data (config/scenarios/*.yaml), docs/paper/READING.md "Scenarios".

A scenario says what differs from the ideal flight: the flying mass (payload), the
controller's model error (the controller's inertia and mass = factor x true), and any
combination of disturbances (rmfc_ros.core.disturbances: `wind` (eq. 38), `noise`
(eq. 37 and beyond), `turbulence` (Dryden), `air_wind`, `delay`). Every key is checked:
an unknown or misspelt one is a one-line error. `seed` seeds every random disturbance.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from rmfc_ros.core import disturbances
from rmfc_ros.core.model import ModelParams
from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.validation import ConfigError, require_nonnegative, require_positive


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str = ""
    payload_mass_factor: float = 1.0      # flying mass / vehicle mass
    model_inertia_factor: float = 1.0     # controller's inertia / true inertia
    model_mass_factor: float = 1.0        # controller's mass / vehicle mass
    seed: int = 0                         # seed of the random disturbances
    disturbances: dict = field(default_factory=dict)   # scenario key -> its parameters

    def __post_init__(self):
        require_positive("payload_mass_factor", self.payload_mass_factor)
        require_positive("model_inertia_factor", self.model_inertia_factor)
        require_positive("model_mass_factor", self.model_mass_factor)
        if not isinstance(self.seed, int) or isinstance(self.seed, bool):
            raise ConfigError(f"seed must be an integer, got {self.seed!r}")
        require_nonnegative("seed", self.seed)
        self.build()   # validate every disturbance's parameters now

    def controller_model(self, vehicle: ModelParams) -> ModelParams:
        """The nominal model the controller and estimator use in this scenario."""
        return vehicle.scaled(self.model_mass_factor, self.model_inertia_factor)

    def with_seed(self, seed: int) -> "Scenario":
        return replace(self, seed=int(seed))

    def build(self) -> list:
        """Fresh disturbance objects (random ones seeded by `seed`), in YAML order."""
        reg = disturbances.registry()
        return [reg[k].from_dict(v, self.seed) for k, v in self.disturbances.items()]

    @property
    def noise_amplitude(self) -> float:
        """Nc of eq. (37) [m, rad], 0 without noise."""
        return float((self.disturbances.get("noise") or {}).get("amplitude", 0.0))


SCALARS = tuple(f.name for f in fields(Scenario) if f.name != "disturbances")


def scenario_from_dict(data: dict, where: str = "scenario") -> Scenario:
    """A Scenario from a YAML mapping: scalar keys and disturbance keys, nothing else."""
    reg = disturbances.registry()
    known = list(SCALARS) + sorted(reg)
    unknown = [k for k in data if k not in known]
    if unknown:
        raise ConfigError(f"{where}: unknown key {unknown[0]!r}; expected one of {known}")
    scalars = {k: v for k, v in data.items() if k in SCALARS}
    dist = {k: v for k, v in data.items() if k in reg}
    try:
        return Scenario(**scalars, disturbances=dist)
    except ConfigError as e:
        raise ConfigError(f"{where}: {e}") from None
    except TypeError as e:
        raise ConfigError(f"{where}: {e}") from None


def scenario_path(name_or_path: str) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        return p
    return config_dir() / "scenarios" / f"{name_or_path}.yaml"


def available_scenarios() -> list[str]:
    return sorted(p.stem for p in (config_dir() / "scenarios").glob("*.yaml"))


DEFAULT_SCENARIO = "basic"      # the paper's nominal case: what a flight that names none flies


def load_scenario(name_or_path: str) -> Scenario:
    """A scenario by name (config/scenarios/<name>.yaml) or by the path of a YAML file."""
    path = scenario_path(name_or_path)
    if not path.is_file():
        raise ConfigError(f"unknown scenario {name_or_path!r}: no file {path} "
                          f"(available: {', '.join(available_scenarios())})")
    data = read_mapping(path, "scenario file")
    data.setdefault("name", path.stem)
    return scenario_from_dict(data, f"scenario file {path}")


DRAWN = ("mass_factor", "inertia_factor", "noise_amplitude", "wind_amplitude", "wind_phase",
         "turbulence_intensity")


def with_draws(scenario: Scenario, vehicle, p: dict) -> tuple:
    """(Scenario, Vehicle) of one Monte Carlo flight: p maps names of DRAWN to values and
    may hold `noise_seed`. mass_factor scales the scenario's flying mass; inertia_factor
    the vehicle's true inertia, while the controller keeps the nominal one (its model
    error grows accordingly); noise_amplitude sets eq. 37's Nc [m, rad] (adding noise to
    a scenario without); wind_amplitude scales the eq. 38 gust's amplitudes and
    wind_phase [s] shifts its t_ref (both need `wind`); turbulence_intensity sets the
    Dryden W20 [m/s] (adding turbulence)."""
    unknown = sorted(set(p) - set(DRAWN) - {"noise_seed"})
    if unknown:
        raise ConfigError(f"unknown drawn parameter {unknown[0]!r}; expected one of {list(DRAWN)}")
    dist = {k: dict(v or {}) for k, v in scenario.disturbances.items()}
    if "noise_amplitude" in p:
        dist.setdefault("noise", {})["amplitude"] = max(0.0, float(p["noise_amplitude"]))
    if "turbulence_intensity" in p:
        dist.setdefault("turbulence", {})["w20"] = max(0.0, float(p["turbulence_intensity"]))
    for k in ("wind_amplitude", "wind_phase"):
        if k in p and "wind" not in dist:
            raise ConfigError(f"{k} needs a scenario with `wind`; {scenario.name} has none")
    if "wind_amplitude" in p:
        base = dist["wind"].get("amplitudes", disturbances.registry()["wind"].amplitudes)
        dist["wind"]["amplitudes"] = [a * float(p["wind_amplitude"]) for a in base]
    if "wind_phase" in p:
        t_ref = dist["wind"].get("t_ref", disturbances.registry()["wind"].t_ref)
        dist["wind"]["t_ref"] = t_ref + float(p["wind_phase"])
    inertia = float(p.get("inertia_factor", 1.0))
    body = vehicle if inertia == 1.0 else vehicle.replace(Ix=vehicle.Ix * inertia, Iy=vehicle.Iy * inertia,
                                                          Iz=vehicle.Iz * inertia)
    sc = replace(scenario, disturbances=dist,
                 payload_mass_factor=scenario.payload_mass_factor * float(p.get("mass_factor", 1.0)),
                 model_inertia_factor=scenario.model_inertia_factor / inertia,
                 seed=int(p.get("noise_seed", scenario.seed)))
    return sc, body


def scenario_to_dict(scenario: Scenario) -> dict:
    """The YAML mapping that scenario_from_dict reads back to the same Scenario."""
    d = {k: getattr(scenario, k) for k in SCALARS}
    d.update({k: dict(v or {}) for k, v in scenario.disturbances.items()})
    return d
