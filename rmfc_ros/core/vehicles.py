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
"""Vehicles as data (config/vehicles/<name>.yaml): the body the simulator flies and the
nominal model the controller is given (rmfc_ros.core.model), from one file.

Rotor geometry: `layout` plus (rotor 1 on +x, then clockwise seen from above: 2 on -y,
3 on -x, 4 on +y) or x (rotor 1 at +45 deg, front-left, then clockwise), `arm` [m] from the
centre to each rotor, `spins` +1 for a rotor turning about +z (counter-clockwise seen
from above), -1 otherwise. A rotor turning about +z pushes the body about -z, so the
wrench of rotor speeds Omega [rad/s] is (u1, u2, u3, u4) = A Omega^2 with the columns
A_i = (b, b y_i, -b x_i, -d s_i) (mixer()). An explicit `rotors: [[x, y, spin], ...]`
replaces layout and arm.

"rotorpy:<name>" is a vehicle of RotorPy's own parameter files
(rotorpy/vehicles/<name>_params.py, e.g. crazyflie, hummingbird): the same data read
into a Vehicle (rotorpy_vehicle()), so the controllers' nominal model and the rotorpy
plant (rmfc_ros.plant.rotorpy_plant) come from one file; `rotorpy` names it.

`gains` names the directory of the gains tuned on the vehicle (config/gains/<gains>/<law>.yaml):
a flight that names no gains file flies those (Vehicle.gains_file), because a law's gains
belong to the body they were tuned on (the AR.Drone's lose a Crazyflie with its 72 ms
motor lag). RotorPy's vehicles take config/gains/robust-rotorpy-<name> where it exists.
"""
from __future__ import annotations

import importlib
import logging
import math
import pkgutil
from dataclasses import dataclass, fields
from functools import lru_cache
from pathlib import Path

import numpy as np

from rmfc_ros.core.model import GRAVITY, ModelParams
from rmfc_ros.core.paths import config_dir, read_mapping
from rmfc_ros.core.validation import ConfigError, losses, require_nonnegative, require_positive, require_vector

DEFAULT_VEHICLE = "ardrone"
# rotor angles [deg] about +z from +x, in rotor order, and the spins of a 4-rotor layout
LAYOUTS = {"plus": (0.0, -90.0, 180.0, 90.0), "x": (45.0, -45.0, -135.0, 135.0)}
DEFAULT_SPINS = (1, -1, 1, -1)
ROTORPY = "rotorpy:"     # the prefix of RotorPy's vehicles
# the plants a flight may fly on, each with its default vehicle: the paper's model
# (rmfc_ros.plant.paper), RotorPy's Multirotor (rmfc_ros.plant.rotorpy_plant, RotorPy's vehicles
# only); rmfc_ros.plant.BODIES has their classes
PLANTS = {"paper": DEFAULT_VEHICLE, "rotorpy": "crazyflie"}


@dataclass(frozen=True)
class Vehicle:
    """A multirotor's physical data, SI units. `source` says where the numbers come from."""

    name: str
    m: float                      # [kg]
    Ix: float                     # principal inertias [kg m^2]
    Iy: float
    Iz: float
    thrust_coeff: float           # b: rotor thrust = b Omega^2 [N s^2]
    drag_coeff: float             # d: rotor reaction torque = d Omega^2 [N m s^2]
    arm: float = 0.0              # [m], with layout
    layout: str = "plus"
    spins: tuple = DEFAULT_SPINS
    rotors: tuple = ()            # ((x [m], y [m], spin), ...): overrides layout/arm
    Kft: tuple = (0.0, 0.0, 0.0)  # translational friction [N s/m], also the air-relative drag
    Kfa: tuple = (0.0, 0.0, 0.0)  # rotational friction [N m s/rad]
    rotor_inertia: float = 0.0    # Jr [kg m^2]
    gyroscopic: bool = True
    max_speed_factor: float = 2.0  # rotor speed limit / hover speed
    motor_time_constant: float = 0.0   # [s]; 0 = the rotors follow at once
    substeps: int = 2             # RK4 steps per control period (a simulator setting)
    g: float = GRAVITY
    source: str = ""
    rotorpy: str = ""             # the RotorPy parameter file it was read from (rotorpy_vehicle)
    gains: str = ""               # its tuned gains: a directory of <law>.yaml (gains_file)
    # ((law, case, why), ...): the shipped cases a law loses on this vehicle's default
    # gains, and why (test_registries flies every one and holds the list to it): a
    # scenario's name, "step" (the 1 m step) or "step+<disturbance key>" (the step through
    # that disturbance's EXAMPLE; a law that loses the step loses these too); in the
    # file a mapping law -> {case: why}
    loses: tuple = ()

    def __post_init__(self):
        for k in ("m", "Ix", "Iy", "Iz", "g", "thrust_coeff", "drag_coeff", "max_speed_factor"):
            require_positive(f"vehicle.{k}", getattr(self, k))
        for k in ("rotor_inertia", "motor_time_constant", "arm"):
            require_nonnegative(f"vehicle.{k}", getattr(self, k))
        for k in ("Kft", "Kfa"):
            object.__setattr__(self, k, tuple(require_vector(f"vehicle.{k}", getattr(self, k), 3,
                                                             require_nonnegative)))
        if not isinstance(self.substeps, int) or self.substeps < 1:
            raise ConfigError(f"vehicle.substeps must be an integer >= 1, got {self.substeps!r}")
        object.__setattr__(self, "rotors", self._geometry())
        A = self.mixer()
        A = A / np.abs(A).max(axis=1, keepdims=True)    # rows in their own units
        if np.linalg.cond(A) > 1e8:
            raise ConfigError(f"vehicle {self.name}: the rotor geometry cannot produce every "
                              "wrench (singular mixer)")

    def _geometry(self) -> tuple:
        if self.rotors:
            rotors = tuple(tuple(require_vector("vehicle.rotors[]", r, 3)) for r in self.rotors)
        else:
            if self.layout not in LAYOUTS:
                raise ConfigError(f"vehicle.layout must be one of {sorted(LAYOUTS)}, got {self.layout!r}")
            require_positive("vehicle.arm", self.arm)
            spins = require_vector("vehicle.spins", self.spins, 4)
            rotors = []
            for a, s in zip(LAYOUTS[self.layout], spins):
                c, sn = math.cos(math.radians(a)), math.sin(math.radians(a))
                # exact zeros on the axes of a plus frame (cos 90 deg is 6e-17)
                rotors.append((0.0 if abs(c) < 1e-12 else self.arm * c,
                               0.0 if abs(sn) < 1e-12 else self.arm * sn, float(s)))
            rotors = tuple(rotors)
        if len(rotors) != 4 or any(abs(r[2]) != 1.0 for r in rotors):
            raise ConfigError(f"vehicle {self.name}: 4 rotors with spin +1 or -1 expected")
        return rotors

    def mixer(self) -> np.ndarray:
        """A, (4, 4): (u1 [N], u2, u3, u4 [N m]) = A Omega^2 (module docstring)."""
        b, d = self.thrust_coeff, self.drag_coeff
        return np.array([[b] * 4, [b * r[1] for r in self.rotors], [-b * r[0] for r in self.rotors],
                         [-d * r[2] for r in self.rotors]])

    @property
    def hover_speed(self) -> float:
        """Rotor speed [rad/s] that holds the mass m in hover."""
        return math.sqrt(self.m * self.g / (4.0 * self.thrust_coeff))

    def actuators(self) -> tuple:
        """(mixer, its inverse, rotor speed limit^2, motor time constant [s]) for
        NominalModel(actuators=...)."""
        A = self.mixer()
        return A, np.linalg.inv(A), (self.max_speed_factor * self.hover_speed) ** 2, self.motor_time_constant

    def model_params(self) -> ModelParams:
        """The nominal model of eq. (1)-(6) for this vehicle (before a scenario's errors)."""
        return ModelParams(self.m, self.Ix, self.Iy, self.Iz, self.g)

    def gains_file(self, controller: str) -> str:
        """The gains file tuned for this vehicle of a law: <gains>/<controller>.yaml, `gains`
        a directory under config/gains or a path; "" when it has none (the law's
        config/gains/<controller>.yaml then, tuned on the AR.Drone)."""
        if not self.gains:
            return ""
        where = Path(self.gains) if Path(self.gains).is_absolute() else config_dir() / "gains" / self.gains
        path = where / f"{controller}.yaml"
        if not path.is_file():
            _say_fallback(self.name, str(where), controller)
            return ""
        return str(path)

    def replace(self, **changes) -> "Vehicle":
        return vehicle_from_dict({**vehicle_to_dict(self), **changes})


@lru_cache(maxsize=None)
def _say_fallback(vehicle: str, where: str, controller: str) -> None:
    """Once per process and case, in one line: a vehicle's gains directory that lacks a law
    flies the AR.Drone's file for it (a law that diverged on another vehicle this way did
    so silently)."""
    logging.getLogger("rmfc_ros.gains").warning(
        f"vehicle {vehicle}: {where} has no {controller}.yaml; {controller} flies config/gains/{controller}.yaml, "
        "tuned on the AR.Drone (rmfc tune writes one for this vehicle)")


def vehicle_to_dict(v: Vehicle) -> dict:
    """The YAML mapping (lists, not tuples) that vehicle_from_dict reads back to v."""
    def plain(x):
        return [plain(y) for y in x] if isinstance(x, tuple) else x
    out = {f.name: plain(getattr(v, f.name)) for f in fields(v)}
    out["loses"] = {}
    for law, scenario, why in v.loses:
        out["loses"].setdefault(law, {})[scenario] = why
    return out


# the long names a vehicle file may use instead: mass [kg] for m, inertia [kg m^2] for Ix, Iy, Iz
ALIASES = {"mass": ("m",), "inertia": ("Ix", "Iy", "Iz")}


def vehicle_from_dict(d: dict, where: str = "vehicle") -> Vehicle:
    names = {f.name for f in fields(Vehicle)}
    d = dict(d)
    for alias, keys in ALIASES.items():
        if alias not in d:
            continue
        if set(keys) & set(d):
            raise ConfigError(f"{where}: {alias} and {', '.join(sorted(set(keys) & set(d)))} both given; choose one")
        value = d.pop(alias)
        values = [value] if len(keys) == 1 else value
        if not isinstance(values, list) or len(values) != len(keys):
            raise ConfigError(f"{where}: {alias} must be {'a number' if len(keys) == 1 else '[Ix, Iy, Iz]'}, "
                              f"got {value!r}")
        d.update(zip(keys, values))
    unknown = set(d) - names
    if unknown:
        raise ConfigError(f"{where}: unknown keys {sorted(unknown)}; expected {sorted(names)}")
    missing = {"name", "m", "Ix", "Iy", "Iz", "thrust_coeff", "drag_coeff"} - set(d)
    if missing:
        raise ConfigError(f"{where}: missing keys {sorted(missing)}")
    for k in ("spins", "rotors"):
        if k in d:
            d[k] = tuple(tuple(x) if isinstance(x, list) else x for x in d[k])
    if "loses" in d:
        d["loses"] = losses(d["loses"] or {}, where, "law")
    return Vehicle(**d)


def vehicles_dir() -> Path:
    return config_dir() / "vehicles"


def available_vehicles() -> list[str]:
    return sorted(p.stem for p in vehicles_dir().glob("*.yaml"))


def rotorpy_vehicle(name: str) -> Vehicle:
    """RotorPy's vehicle `name` (rotorpy/vehicles/<name>_params.py) as a Vehicle: its mass,
    principal inertias, k_eta and k_m, rotor positions, spins (RotorPy's rotor_directions
    are the yaw torque's sign, the opposite of `spins`), rotor speed limit and tau_m. Its
    aerodynamics (rotor and parasitic drag) stay RotorPy's: the rotorpy plant reads them
    from the file; the paper plant flies the Vehicle without them."""
    try:
        # deferred: RotorPy's data files come with the experiments extra
        module = importlib.import_module(f"rotorpy.vehicles.{name}_params")
    except ImportError:
        try:
            files = importlib.import_module("rotorpy.vehicles")     # deferred: as above
        except ImportError:
            raise ConfigError(f"vehicle {ROTORPY}{name} needs the rotorpy package: pip install "
                              "'rmfc_ros[experiments]'") from None
        have = sorted(m.name[:-7] for m in pkgutil.iter_modules(files.__path__) if m.name.endswith("_params"))
        raise ConfigError(f"unknown vehicle {ROTORPY}{name}: RotorPy has {', '.join(have)}") from None
    q = module.quad_params
    if q["num_rotors"] != 4 or any(q.get(k, 0.0) for k in ("Ixy", "Ixz", "Iyz")):
        raise ConfigError(f"{ROTORPY}{name}: 4 rotors and principal inertia axes expected")
    pairs = zip(q["rotor_pos"].values(), q["rotor_directions"])
    rotors = tuple((float(r[0]), float(r[1]), -float(s)) for r, s in pairs)
    hover = math.sqrt(q["mass"] * GRAVITY / (4.0 * q["k_eta"]))
    from importlib.metadata import version as installed  # deferred: 27 ms of every node's start-up
    version = installed("rotorpy")
    tuned = f"robust-rotorpy-{name}"       # its gains, where the project has tuned them
    return Vehicle(name=f"{ROTORPY}{name}", m=q["mass"], Ix=q["Ixx"], Iy=q["Iyy"], Iz=q["Izz"],
                   thrust_coeff=q["k_eta"], drag_coeff=q["k_m"], rotors=rotors,
                   arm=float(np.linalg.norm(rotors[0][:2])), gyroscopic=False,
                   max_speed_factor=q["rotor_speed_max"] / hover, motor_time_constant=q["tau_m"],
                   source=f"RotorPy {version} rotorpy/vehicles/{name}_params.py",
                   rotorpy=name, gains=tuned if (config_dir() / "gains" / tuned).is_dir() else "")


@lru_cache(maxsize=64)
def load_vehicle(name_or_path: str = DEFAULT_VEHICLE) -> Vehicle:
    """A vehicle by name (config/vehicles/<name>.yaml), by the path of a YAML file, or
    RotorPy's as "rotorpy:<name>" (rotorpy_vehicle)."""
    if name_or_path.startswith(ROTORPY):
        return rotorpy_vehicle(name_or_path[len(ROTORPY):])
    p = Path(name_or_path)
    path = p if p.suffix in (".yaml", ".yml") else vehicles_dir() / f"{name_or_path}.yaml"
    if not path.is_file():
        raise ConfigError(f"unknown vehicle {name_or_path!r}: no file {path} "
                          f"(available: {', '.join(available_vehicles())})")
    data = read_mapping(path, "vehicle file")
    data.setdefault("name", path.stem)
    return vehicle_from_dict(data, f"vehicle file {path}")
