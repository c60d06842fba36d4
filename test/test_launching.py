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
"""The launch files' lifecycle bring-up (rmfc_ros.stack.launching._bring_up) against a
real rclpy node serving get_state/change_state: a response that never arrives (what Fast
DDS does when the client's reader has not matched yet) delays the flight, never strands
the controller inactive."""
import threading
import time
from types import SimpleNamespace

import pytest

rclpy = pytest.importorskip("rclpy")
pytest.importorskip("launch_ros")
from lifecycle_msgs.msg import State, Transition  # noqa: E402
from lifecycle_msgs.srv import ChangeState, GetState  # noqa: E402
from rclpy.callback_groups import ReentrantCallbackGroup  # noqa: E402
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor  # noqa: E402

from rmfc_ros.stack import launching  # noqa: E402

NEXT = {Transition.TRANSITION_CONFIGURE: ("unconfigured", "inactive"),
        Transition.TRANSITION_ACTIVATE: ("inactive", "active")}


class Managed:
    """get_state and change_state of a node named /ctl; `silent` change_state calls make
    their transition but answer only at close(); `refuse` transitions fail."""

    def __init__(self, ctx, silent=0, refuse=()):
        self.node = rclpy.create_node("ctl", context=ctx)
        self.state, self.asked, self.answered = "unconfigured", [], []
        self.silent, self.refuse = silent, refuse
        self.release = threading.Event()
        group = ReentrantCallbackGroup()
        self.node.create_service(GetState, "/ctl/get_state", self.get, callback_group=group)
        self.node.create_service(ChangeState, "/ctl/change_state", self.change, callback_group=group)

    def get(self, request, response):
        response.current_state = State(label=self.state)
        return response

    def change(self, request, response):
        t = request.transition.id
        self.asked.append(t)
        start, goal = NEXT.get(t, (None, None))
        response.success = self.state == start and t not in self.refuse
        if response.success:
            self.state = goal
        if len(self.asked) <= self.silent:
            self.release.wait()
        self.answered.append(t)
        return response


@pytest.fixture
def ros():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    spun = []

    def spin(node, executor):
        executor.add_node(node)
        threading.Thread(target=executor.spin, daemon=True).start()
        spun.append((node, executor))
        return node
    yield ctx, spin
    for node, executor in spun:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
    rclpy.shutdown(context=ctx)


def _bring_up(ctx, spin, server, monkeypatch):
    monkeypatch.setattr(launching, "CALL_WAIT", 0.5)
    spin(server.node, MultiThreadedExecutor(num_threads=3, context=ctx))
    client = spin(rclpy.create_node("launch", context=ctx), SingleThreadedExecutor(context=ctx))
    context = SimpleNamespace(is_shutdown=False)
    t0 = time.monotonic()
    try:
        launching._bring_up("/ctl", client.create_client(GetState, "/ctl/get_state"),
                            client.create_client(ChangeState, "/ctl/change_state"), context)
    finally:
        server.release.set()
        while len(server.answered) < len(server.asked) and time.monotonic() - t0 < 20.0:
            time.sleep(0.01)      # a held answer goes out before the nodes are destroyed
    return time.monotonic() - t0


def test_a_lost_configure_response_still_ends_with_the_node_active(ros, monkeypatch):
    ctx, spin = ros
    server = Managed(ctx, silent=1)
    took = _bring_up(ctx, spin, server, monkeypatch)
    assert server.state == "active"
    assert server.asked == [Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE]
    assert took < 10.0


def test_a_refused_configure_is_asked_once_and_left_unconfigured(ros, monkeypatch):
    ctx, spin = ros
    server = Managed(ctx, refuse=(Transition.TRANSITION_CONFIGURE,))
    _bring_up(ctx, spin, server, monkeypatch)
    assert server.state == "unconfigured"
    assert server.asked == [Transition.TRANSITION_CONFIGURE]


def _fleet(tmp_path, text):
    f = tmp_path / "fleet.yaml"
    f.write_text(text)
    args = {k: d for k, (d, _) in launching.ARGUMENTS.items()}
    return f, lambda: launching.fleet_file(str(f), args)


def test_a_fleet_file_gives_each_enabled_vehicle_its_flight_placement_and_one_duration(tmp_path):
    _, read = _fleet(tmp_path, "vehicles:\n  a: {vehicle: crazyflie, controller: indi, trajectory: figure8,"
                     " initial_position: [1, 2, 0]}\n  b: {enabled: false}\n  c: {trajectory: square}\n")
    got = read()
    assert [name for name, _, _ in got] == ["a", "c"]
    (_, a, view), (_, c, _) = got
    assert (a["vehicle"], a["controller"], a["trajectory"], a["namespace"]) == ("crazyflie", "indi", "figure8", "a")
    assert view == {"world_frame": "world", "origin.x": 1.0, "origin.y": 2.0, "origin.z": 0.0}
    assert a["duration"] == c["duration"] == "40.0"      # the longest trajectory's: the square's


@pytest.mark.parametrize("text, why", [
    ("vehicles:\n  a: {colour: red}\n", "vehicle a: unknown key 'colour'"),
    ("vehicles:\n  a: {controller: rmfcc}\n", "vehicle a: unknown controller 'rmfcc'"),
    ("vehicles:\n  a: {initial_position: [0, 1]}\n", "vehicle a: initial_position must be [x, y, z]"),
    ("vehicles:\n  a: {enabled: false}\n", "no vehicle is enabled"),
    ("vehicles:\n  1a: {}\n", "vehicle 1a: a vehicle is a name"),
    ("robots: {}\n", "unknown key 'robots'"),
    ("vehicles: [a, b]\n", "expected a mapping 'vehicles:'"),
    ("vehicles: {a: {}\n", "is not valid YAML"),
])
def test_a_bad_fleet_file_is_one_line_naming_the_file_and_the_vehicle(tmp_path, text, why):
    f, read = _fleet(tmp_path, text)
    with pytest.raises(launching.ConfigError) as e:
        read()
    assert why in str(e.value) and str(f) in str(e.value) and "\n" not in str(e.value)


def test_the_launch_arguments_of_a_flight_are_its_fields_with_their_defaults_and_help():
    """A flight's launch arguments are Flight's fields, declared once (flight_args.ARGS): the launch's
    defaults make the default Flight, and each argument says what the CLI's option and the
    plant's parameter say (they were three texts, and "basic" a default in seven places)."""
    from dataclasses import fields

    from rmfc_ros.cli.commands import build_parser
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.core.flight_args import FLIGHT_HELP
    from sim_node.plant_node import PARAMS
    assert set(FLIGHT_HELP) == {f.name for f in fields(Flight) if "help" in f.metadata}
    assert set(FLIGHT_HELP) <= set(launching.ARGUMENTS) and len(FLIGHT_HELP) >= 10
    for name, text in FLIGHT_HELP.items():
        assert launching.ARGUMENTS[name][1] == text, name
    assert launching.flight_of({k: d for k, (d, _) in launching.ARGUMENTS.items()}) == Flight()
    run = build_parser()._subparsers._group_actions[0].choices["run"]
    helps = {a.dest: a.help for a in run._actions}
    for name in ("scenario", "plant", "vehicle", "trajectory", "duration", "mode", "realtime_priority"):
        assert helps[name].startswith(FLIGHT_HELP[name]), (name, helps[name])
    plant = {p.name: p for p in PARAMS}
    for name in ("plant", "mode", "duration", "noise_seed"):
        assert plant[name].description == FLIGHT_HELP[name], name
