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
"""Managed (lifecycle) nodes: the controller and the estimator (REP-2002 states).

configure: read the parameters, load and validate the gains and the model, create the
  endpoints (a bad value: the transition fails, saying why, and the node stays
  unconfigured); activate: its outputs publish (lifecycle publishers); deactivate: they
  stop -- the vehicle is the plant's failsafe's within its command timeout; cleanup:
  the endpoints go, parameters may change again.
With `autostart` (the default, what `ros2 run` and `rmfc run` use) a node configures and
activates itself at start, and a bad parameter exits 2 in one line as before; a launch
file with managed:=true starts them unconfigured and drives the transitions.

A subclass implements configure_core() (raise ValueError for a bad setting) and
release_core(); its Health (self.health) says "inactive" while not active, so a plant
does not start a flight on a controller that would not answer.
"""
from __future__ import annotations

from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

from rmfc_ros.ros.params import Param, declare

INACTIVE = "inactive (lifecycle)"
AUTOSTART = Param("autostart", True, "configure and activate at start; false: wait for `ros2 lifecycle set` "
                  "or a launch file")


class ManagedNode(LifecycleNode):
    def __init__(self, name: str, **kw):
        super().__init__(name, **kw)
        self.autostart = declare(self, AUTOSTART)
        self.configured = False
        self.config_error = None
        self.health = None

    # ---- what a subclass gives --------------------------------------------------------
    def configure_core(self) -> None:
        raise NotImplementedError

    def release_core(self) -> None:
        raise NotImplementedError

    # ---- start-up ---------------------------------------------------------------------
    def start(self) -> None:
        """End of the subclass's __init__: autostart, or wait unconfigured."""
        self._hold(INACTIVE.replace("inactive", "unconfigured"))
        if not self.autostart:
            return
        self.trigger_configure()
        if self.config_error:
            raise ValueError(self.config_error)
        self.trigger_activate()

    def _hold(self, why: str | None) -> None:
        if self.health is not None:
            self.health.hold = why

    # ---- transitions ------------------------------------------------------------------
    def on_configure(self, state) -> TransitionCallbackReturn:
        try:
            self.configure_core()
        except ValueError as e:
            self.config_error = str(e)
            if not self.autostart:    # with autostart main() says it, once, and exits 2
                self.get_logger().error(f"configure failed: {e}")
            return TransitionCallbackReturn.FAILURE
        self.config_error = None
        self.configured = True
        self._hold(INACTIVE)
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state) -> TransitionCallbackReturn:
        ret = super().on_activate(state)
        if ret == TransitionCallbackReturn.SUCCESS:
            self._hold(None)
        return ret

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        ret = super().on_deactivate(state)
        self._hold(INACTIVE)
        self.get_logger().warn("deactivated: no outputs; the vehicle is the plant's failsafe's")
        return ret

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        self.release_core()
        self.configured = False
        self._hold("unconfigured (lifecycle)")
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state) -> TransitionCallbackReturn:
        if self.configured:
            self.release_core()
            self.configured = False
        return TransitionCallbackReturn.SUCCESS
