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
"""The templates of docs/templates/ are working plug-ins: each flies (or runs) as the
extension guide (docs/extending.md) says, so a copy of one is a start that works."""
import importlib.util
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
import yaml
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from trajectory_msgs.msg import MultiDOFJointTrajectory

from rmfc_ros.core import disturbances
from rmfc_ros.core.control import factory
from rmfc_ros.core.control.factory import ControlOptions
from rmfc_ros.core.odometry import Odom
from rmfc_ros.core.scenario import load_scenario, scenario_from_dict
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.core.vehicles import vehicle_from_dict
from rmfc_ros.experiments.closed_loop import simulate
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.lifetime import close_nodes
from rmfc_ros.ros.qos import LOOP_QOS

TEMPLATES = Path(__file__).resolve().parents[1] / "docs" / "templates"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"template_{name}", TEMPLATES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod        # dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture
def registered(monkeypatch):
    """The controller template in the registry, as if copied into core/control/laws/."""
    spec = _load("controller_template").SPEC
    known = factory.controllers()
    monkeypatch.setattr(factory, "controllers", lambda: {**known, spec.name: spec})
    return spec


def test_the_controller_template_flies_the_square_as_the_pd_law_it_restates(registered):
    # each on its built-in gains (the template has no gains file; pd's default file is tuned)
    mine = simulate(load_scenario("basic"), ControlOptions(controller="template"), duration=12.0)
    pd = simulate(load_scenario("basic"), ControlOptions(controller="pd"), factory.controller_spec("pd").gains(),
                  duration=12.0)
    assert not mine.diverged and mine.ise() < 0.05
    assert mine.ise() == pytest.approx(pd.ise(), rel=1e-12)


def test_the_trajectory_template_is_flown_and_starts_at_rest():
    traj = _load("trajectory_template").BobTrajectory()
    r0 = traj.sample(0.0)
    assert isinstance(r0, Reference) and np.allclose(r0.position, 0) and np.allclose(r0.velocity, 0)
    log = simulate(load_scenario("basic"), ControlOptions(controller="rmfc"), trajectory=traj)
    assert not log.diverged and log.ise() < 0.05
    assert log.q_true[:, 2].max() > 0.9           # it went up to the 1 m it asks for


def test_the_disturbance_template_pushes_the_vehicle(monkeypatch):
    push = _load("disturbance_template").Push
    monkeypatch.setattr(disturbances, "_REGISTRY", {**disturbances.registry(), push.KEY: push})
    calm = simulate(load_scenario("basic"), ControlOptions(controller="bs"), duration=12.0)
    windy = scenario_from_dict({"name": "pushed", "push": {"force": 2.0}})
    pushed = simulate(windy, ControlOptions(controller="bs"), duration=12.0)
    assert pushed.ise() > 2 * calm.ise()           # BS has no integral action: it sags
    with pytest.raises(Exception, match="unknown key 'strength'"):
        scenario_from_dict({"name": "pushed", "push": {"strength": 1.0}})


def test_a_disturbance_without_a_batch_form_flies_in_the_batched_core_as_in_the_scalar_loop(monkeypatch, tmp_path):
    """The template has no `batch`: rmfc table, sweep and tune fly it anyway (each flight's
    instance called in turn), to the bit what closed_loop.fly gives; a sensor disturbance
    stripped of its batch form too. It stopped the batched core with a ConfigError."""
    from rmfc_ros.core.disturbances.noise import SensorNoise
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.experiments.batch import fly_batch
    from rmfc_ros.experiments.closed_loop import fly
    push = _load("disturbance_template").Push
    monkeypatch.setattr(disturbances, "_REGISTRY", {**disturbances.registry(), push.KEY: push})
    monkeypatch.delattr(SensorNoise, "batch")
    flights = []
    for i, force in enumerate((0.5, 2.0)):
        f = tmp_path / f"pushed{i}.yaml"
        f.write_text(yaml.safe_dump({"name": f"pushed{i}", "seed": i, "push": {"force": force},
                                     "noise": {"amplitude": 0.001}}))
        flights.append(Flight(scenario=str(f), controller="bs", duration=12.0))
    batch = fly_batch(flights)
    for i, f in enumerate(flights):
        assert batch.ise[i] == pytest.approx(fly(f).ise(), rel=1e-12, abs=0)
    assert batch.ise[1] > 2 * batch.ise[0]


def test_the_vehicle_template_loads_and_flies():
    data = yaml.safe_load((TEMPLATES / "vehicle_template.yaml").read_text())
    vehicle = vehicle_from_dict({**data, "name": "template"})
    log = simulate(load_scenario("basic"), ControlOptions(controller="pd"), vehicle=vehicle, duration=10.0)
    assert not log.diverged and log.ise() < 0.1


def test_the_node_template_answers_each_odom_with_its_error_norm():
    node_cls = _load("node_template").ErrorNormNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex, nodes = None, []
    try:
        node = node_cls(context=ctx, parameter_overrides=[Parameter("scale", value=2.0)])
        peer = rclpy.create_node("peer", context=ctx)
        nodes += [node, peer]
        got = []
        peer.create_subscription(Vector3Stamped, "error_norm", lambda m: got.append(m.vector.x), LOOP_QOS)
        ref_pub = peer.create_publisher(MultiDOFJointTrajectory, "reference", LOOP_QOS)
        odom_pub = peer.create_publisher(Odometry, "odom", LOOP_QOS)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(peer)
        end = time.monotonic() + 5.0
        while time.monotonic() < end and not (odom_pub.get_subscription_count() and ref_pub.get_subscription_count()
                                              and node.pub.get_subscription_count()):
            ex.spin_once(timeout_sec=0.05)
        ns = M.step_ns(3, 0.01)
        ref_pub.publish(M.reference_msg(Reference(0.03, np.array([3.0, 4.0, 0.0]), np.zeros(3), np.zeros(3)), ns))
        ex.spin_once(timeout_sec=0.2)
        level = np.array([0.0, 0.0, 0.0, 1.0])
        odom_pub.publish(M.odom_msg(Odom(0.03, np.zeros(3), level, np.zeros(3), np.zeros(3)), ns))
        while time.monotonic() < end and not got:
            ex.spin_once(timeout_sec=0.05)
    finally:
        close_nodes(ex, nodes, ctx)
    assert got == [pytest.approx(10.0)]            # 2 x |(3, 4, 0)|
