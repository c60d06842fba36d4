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
"""The controller-side parameters that controller_node and estimator_node share (the
estimator runs the mode that goes with the law): their spec, and the ControlOptions,
gains and nominal model they give. Apart from rmfc_ros.ros.params so that the other nodes
start without the control laws and their estimator (scipy.signal)."""
from __future__ import annotations

from rmfc_ros.core.control.factory import ControlOptions, controllers, load_gains
from rmfc_ros.core.flight import resolve_gains
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.scenario import DEFAULT_SCENARIO, load_scenario
from rmfc_ros.core.validation import ConfigError
from rmfc_ros.core.vehicles import DEFAULT_VEHICLE, load_vehicle
from rmfc_ros.ros.params import Param, declare, declare_params

# the controller side, shared by controller_node and estimator_node; defaults are the
# default law's ControlOptions (a law's gains file may change its windows and filter:
# control_params declares those with the chosen law's)
_BASE = ControlOptions()
CONTROL_PARAMS = (
    Param("controller", _BASE.controller, "control law", choices=tuple(controllers()), registry="controllers"),
    Param("estimator_mode", "default", "estimator mode; default = the controller's"),
    Param("window_position", _BASE.window_position,
          "differentiator window, position rows (odd)", (5, 401)),
    Param("window_attitude", _BASE.window_attitude,
          "differentiator window, attitude rows (odd)", (5, 401)),
    Param("feedforward", _BASE.feedforward, "add chi_r'' to the position law", live=True),
    Param("command_filter_wn", _BASE.command_filter_wn,
          "reference-angle filter [rad/s], 0 = differences", (0.0, 1000.0)),
    Param("max_tilt", _BASE.max_tilt, "tilt limit of eq. 5 [rad]", (0.01, 1.5), live=True),
    Param("period", _BASE.Ts, "control period [s]", (0.001, 0.1)),
    Param("gains_file", "", "gains YAML; empty = the vehicle's (its gains: directory), else "
          "config/gains/<controller>.yaml"),
    Param("scenario", DEFAULT_SCENARIO, "scenario whose model error the controller has"),
    Param("vehicle", DEFAULT_VEHICLE, "vehicle name or YAML whose nominal model the controller has"),
)
# the vehicle (whose gains are the default) and the gains file are read before the windows
# and the filter, whose defaults the file may set
_GAINS_FILE, _VEHICLE = (next(p for p in CONTROL_PARAMS if p.name == n) for n in ("gains_file", "vehicle"))
_REST = tuple(p for p in CONTROL_PARAMS[1:] if p not in (_GAINS_FILE, _VEHICLE))
# parameter -> the ControlOptions field it sets (the same name, but the period's)
_OPTION = {p.name: "Ts" if p.name == "period" else p.name for p in CONTROL_PARAMS
           if p.name in ("window_position", "window_attitude", "feedforward", "command_filter_wn", "max_tilt",
                         "period")}


def control_params(node) -> tuple:
    """(ControlOptions, gains, NominalModel) from CONTROL_PARAMS; a window or filter not set
    takes the chosen law's default (its gains file's options, else ControlOptions')."""
    c = declare(node, CONTROL_PARAMS[0])
    vehicle, gains_file = declare(node, _VEHICLE), declare(node, _GAINS_FILE)
    try:
        body = load_vehicle(vehicle)
        gains_file = resolve_gains(c, body, gains_file) or None
        chosen = ControlOptions(controller=c, gains_file=gains_file)
    except ConfigError as e:
        raise ValueError(str(e)) from None
    v = declare_params(node, _REST, {p: getattr(chosen, o) for p, o in _OPTION.items()})
    try:
        opts = ControlOptions(controller=c, gains_file=gains_file, estimator_mode=v.estimator_mode,
                              **{o: getattr(v, p) for p, o in _OPTION.items()})
        gains = load_gains(c, gains_file)
        design = body.model_params()
        model = NominalModel(load_scenario(v.scenario).controller_model(design), design, body.actuators())
    except ConfigError as e:
        raise ValueError(str(e)) from None
    return opts, gains, model


def declare_control_params(node) -> None:
    """Declare the controller-side parameters now (a managed node reads them at configure,
    and `ros2 param set` may change them before); a bad value is reported there."""
    try:
        control_params(node)
    except ValueError as e:
        if not getattr(node, "autostart", True):
            node.get_logger().warn(f"{e} (configure will refuse this)")
