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
"""One flight as a value: what flies (controller, its options and gains), what it flies in
(scenario, vehicle, trajectory, drawn parameters), for how long and how (time mode).

Every entry point takes a Flight: the headless loop (experiments.closed_loop.fly), the
batched core (experiments.batch.Case.of), the in-process and multi-process ROS stacks
and the launch files' parameters (rmfc_ros.stack), `rmfc table`'s runs, the sweep's
flights and the tuner's candidates. It is frozen and checked when made: a name that is
not registered, a file that does not load or a value out of range is a ConfigError in
one line, before anything flies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from rmfc_ros.core.control.factory import ControlOptions, controllers, load_gains
from rmfc_ros.core.flight_args import ARGS, EXTERNAL, MAX_DURATION, MODES, flight_seconds
from rmfc_ros.core.scenario import DRAWN, Scenario, load_scenario, with_draws
from rmfc_ros.core.timebase import MAX_PRIORITY
from rmfc_ros.core.trajectories import Trajectory, load_trajectory
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import PLANTS, ROTORPY, Vehicle, load_vehicle

OPTIONS = tuple(f.name for f in fields(ControlOptions) if f.name != "controller")


class FrozenDict(dict):
    """A dict that refuses changes (a Flight's options and draws), and pickles (a pool's jobs)."""

    def _refuse(self, *args, **kwargs):
        raise TypeError("a Flight is frozen: make a new one with Flight.replace")

    __setitem__ = __delitem__ = update = pop = popitem = clear = setdefault = _refuse

    def __reduce__(self):
        return FrozenDict, (dict(self),)


def resolve_gains(controller: str, vehicle: Vehicle, given: str = "") -> str:
    """The one decision of which gains file a flight of `controller` on `vehicle` flies,
    for every route (Flight for headless, batch, table, sweep, tune and the launch files;
    the controller node's parameters for `ros2 run`): the file `given`, else the one tuned
    on the vehicle (Vehicle.gains_file, which says once in one line when its directory
    lacks the law), else "": config/gains/<controller>.yaml, else the law's built-in
    defaults (control.factory.load_gains)."""
    return given or vehicle.gains_file(controller)


def _field(name: str):
    """A Flight field declared by its argument (flight_args.ARGS: its default and help)."""
    default, text = ARGS[name]
    return field(default=default, metadata={"help": text})


@dataclass(frozen=True)
class Flight:
    """Each field says what it is beside it (its help, FLIGHT_HELP). options: ControlOptions
    fields (estimator_mode, feedforward, ...); draws: Monte Carlo draws
    (rmfc_ros.core.scenario.with_draws: mass_factor, inertia_factor, noise_amplitude, ...,
    noise_seed). Resolved when made: `seconds` [s], the duration that flies; `gains_path`,
    the gains file that flies (resolve_gains; "" = config/gains/<controller>.yaml, else the
    built-ins); an empty vehicle is the plant's default (PLANTS), and with rotorpy a bare
    name is RotorPy's ("crazyflie" is "rotorpy:crazyflie"). EXTERNAL flies through ROS
    only, with no gains or options of ours; mode, realtime_priority and viz are ROS only."""

    # each field's default and help are its argument's (flight_args.ARGS), declared once there
    scenario: str = _field("scenario")
    controller: str = _field("controller")
    vehicle: str = _field("vehicle")
    trajectory: str = _field("trajectory")
    duration: float = _field("duration")
    noise_seed: int = _field("noise_seed")
    gains_file: str = _field("gains_file")
    options: dict = field(default_factory=dict)
    draws: dict = field(default_factory=dict)
    mode: str = _field("mode")
    realtime_priority: int = _field("realtime_priority")
    viz: bool = _field("viz")
    plant: str = _field("plant")
    seconds: float = field(init=False, compare=False)
    gains_path: str = field(init=False, compare=False)

    def __post_init__(self):
        if self.controller not in controllers() and not self.external:
            raise ConfigError(f"unknown controller {self.controller!r}; registered: {', '.join(controllers())}, "
                              f"or {EXTERNAL} (your own node)")
        if self.external and (self.options or self.gains_file):
            raise ConfigError("an external controller has its own gains and options: none can be given here")
        if self.mode not in MODES:
            raise ConfigError(f"mode {self.mode!r} must be one of {MODES}")
        rt = self.realtime_priority
        if not (isinstance(rt, int) and not isinstance(rt, bool) and 0 <= rt <= MAX_PRIORITY):
            raise ConfigError(f"realtime priority must be an integer in [0, {MAX_PRIORITY}] (0 = normal "
                              f"scheduling), got {rt!r}")
        if self.plant not in PLANTS:
            raise ConfigError(f"plant {self.plant!r} must be one of {tuple(PLANTS)}")
        if not self.vehicle:
            object.__setattr__(self, "vehicle", PLANTS[self.plant])
        if self.plant == "rotorpy" and ":" not in self.vehicle and not self.vehicle.endswith((".yaml", ".yml")):
            object.__setattr__(self, "vehicle", ROTORPY + self.vehicle)
        d = self.duration
        if not (isinstance(d, (int, float)) and math.isfinite(d) and 0.0 <= d <= MAX_DURATION):
            raise ConfigError(f"duration must be a number of seconds in [0, {MAX_DURATION:g}] (0 = the "
                              f"trajectory's), got {d!r}")
        if not isinstance(self.noise_seed, int) or self.noise_seed < -1:
            raise ConfigError(f"noise seed must be an integer >= 0 (or -1: the scenario's), got {self.noise_seed!r}")
        unknown = sorted(set(self.draws) - set(DRAWN) - {"noise_seed"})
        if unknown:
            raise ConfigError(f"unknown drawn parameter {unknown[0]!r}; expected one of {list(DRAWN)}")
        bad = sorted(set(self.options) - set(OPTIONS))
        if bad:
            raise ConfigError(f"unknown controller option {bad[0]!r}; expected one of {list(OPTIONS)}")
        object.__setattr__(self, "options", FrozenDict(self.options))
        object.__setattr__(self, "draws", FrozenDict(self.draws))
        load_scenario(self.scenario)
        body = load_vehicle(self.vehicle)
        if self.plant == "rotorpy" and not body.rotorpy:
            raise ConfigError(f"plant rotorpy flies RotorPy's vehicles (e.g. crazyflie, hummingbird), "
                              f"not {self.vehicle!r}")
        object.__setattr__(self, "gains_path", "" if self.external else
                           resolve_gains(self.controller, body, self.gains_file))
        if not self.external:
            self.control_options()                  # the options name real fields with valid values
        object.__setattr__(self, "seconds", flight_seconds(d, self.load_trajectory()))

    @property
    def external(self) -> bool:
        """The controller is the user's own node (EXTERNAL): the stack starts all but it."""
        return self.controller == EXTERNAL

    def _ours(self) -> None:
        if self.external:
            raise ConfigError("an external controller flies only through ROS, as its own node (no headless or "
                              "batched flight, no gains of ours)")

    def replace(self, **changes) -> "Flight":
        """A copy with some fields changed, checked again."""
        return replace(self, **changes)

    def control_options(self) -> ControlOptions:
        """The options this flight flies with: its own, else its gains file's (or the
        default file's), else the built-in values (control.factory.ControlOptions)."""
        self._ours()
        return ControlOptions(controller=self.controller, gains_file=self.gains_path or None, **self.options)

    def gains(self):
        """The gains of gains_file (the vehicle's when none was given), else the
        controller's default file."""
        self._ours()
        return load_gains(self.controller, self.gains_path or None)

    def load_trajectory(self) -> Trajectory:
        return load_trajectory(self.trajectory)

    def models(self) -> tuple[Scenario, Vehicle]:
        """(Scenario, Vehicle) this flight flies: the noise seed and the draws applied."""
        sc = load_scenario(self.scenario)
        if self.noise_seed >= 0:
            sc = sc.with_seed(self.noise_seed)
        return with_draws(sc, load_vehicle(self.vehicle), dict(self.draws)) if self.draws else \
            (sc, load_vehicle(self.vehicle))
