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
"""Replay of recorded bags through real nodes, and the GA tuner."""
import time
from collections import Counter

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from rmfc_ros.core.flight import Flight
from rmfc_ros.experiments.score import bag_series, score_bag
from rmfc_ros.ros import messages as M
from rmfc_ros.ros.lifetime import close_nodes
from rmfc_ros.ros.qos import LOOP_QOS
from rmfc_ros.ros.replay import Replayer
from rmfc_ros.stack.inprocess import run_stack


@pytest.fixture(scope="module")
def short_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp("replay") / "wind-rmfc"
    assert run_stack(Flight(scenario="wind", duration=15.0), bag)["done"]
    return bag


def _wait_matched(ex, rep, node, timeout=30.0):
    """Until the replay's publishers and `node`'s subscriptions to them have matched, both
    sides: a subscription that has not yet seen its publisher drops what comes first
    (a recorder missed stamp 0's message on a loaded machine)."""
    subs = [s for s in node.subscriptions if s.topic_name in rep.pubs]
    end = time.monotonic() + timeout
    while not (rep.matched() and all(s.get_publisher_count() >= 1 for s in subs)):
        assert time.monotonic() < end, "the replay's publishers and the node never matched"
        ex.spin_once(timeout_sec=0.05)


def test_controller_driven_by_replayed_odometry_repeats_its_commands(short_bag):
    from geometry_msgs.msg import WrenchStamped

    from rmfc_ros.ros.nodes.controller_node import ControllerNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex, nodes = None, []
    try:
        ctrl = ControllerNode(context=ctx, parameter_overrides=[Parameter("scenario", value="wind")])
        player = rclpy.create_node("player", context=ctx)
        nodes += [ctrl, player]
        got = {}
        player.create_subscription(WrenchStamped, "cmd_wrench",
                                   lambda m: got.__setitem__(M.to_ns(m.header.stamp), M.wrench_from_msg(m)), LOOP_QOS)
        rep = Replayer(player, short_bag, ["/odom", "/reference", "/disturbance"])
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(ctrl)
        ex.add_node(player)
        _wait_matched(ex, rep, ctrl)

        def wait_for(ns):   # as fast as the controller takes them, open loop
            end = time.monotonic() + 5
            while ns not in got and time.monotonic() < end:
                ex.spin_once(timeout_sec=0.01)
        rep.play(rate=0, after_each=wait_for)
        recorded = bag_series(short_bag)
        stamps = np.round(recorded["t"] * 1e9).astype(int)
        replayed = np.array([got[s] for s in stamps])
        np.testing.assert_allclose(replayed, recorded["cmd"], atol=1e-12, rtol=0)
    finally:
        close_nodes(ex, nodes, ctx)


def test_replayed_bag_recorded_again_scores_the_same(short_bag, tmp_path):
    from rmfc_ros.ros.nodes.recorder_node import RecorderNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex, nodes = None, []
    try:
        rec = RecorderNode(context=ctx, parameter_overrides=[Parameter("bag", value=str(tmp_path / "again"))])
        player = rclpy.create_node("player", context=ctx)
        nodes += [rec, player]
        rep = Replayer(player, short_bag)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(rec)
        ex.add_node(player)
        _wait_matched(ex, rep, rec)
        # a stamp is ~13 messages (the loop's and viz_node's): each stamp is spun until the
        # recorder's callbacks took every one of them, or it falls behind the reliable queues'
        # depth of 100 and loses samples (spinning a fixed 40 times a stamp took 56 s)
        taken = [0]

        def counted(callback):
            def cb(*args):
                taken[0] += 1
                return callback(*args)
            return cb
        subscribers = Counter()
        for sub in rec.subscriptions:
            sub.callback = counted(sub.callback)
            subscribers[sub.topic_name] += 1
        per_stamp = Counter()
        for ns, topic, _, _ in rep.messages:
            per_stamp[ns] += subscribers[topic]
        due = [0]

        def taken_up_to(ns):
            due[0] += per_stamp[ns]
            end = time.monotonic() + 5
            while taken[0] < due[0]:
                assert time.monotonic() < end, f"by stamp {ns} the recorder took {taken[0]} of {due[0]} messages"
                ex.spin_once(timeout_sec=0.01)
        rep.play(rate=0, after_each=taken_up_to)
    finally:
        close_nodes(ex, nodes, ctx)    # the recorder closes its bag
    again, first = score_bag(tmp_path / "again"), score_bag(short_bag)
    assert again["ise"] == pytest.approx(first["ise"], rel=1e-12)
    # the plant's verdict is replayed too (diagnostics go out transient local, as the nodes
    # publish them: volatile, the recorder matched none), and it is not taken as a flight's:
    # the player, not a plant, published it
    assert (first["outcome"], first["complete"], again["outcome"]) == ("completed", True, "completed")
    assert again["problems"] == ["/player published diagnostics with no status of its own: "
                                 "the run's outcome may not be the plant's"]
    assert not again["truncated"] and (tmp_path / "again" / "metadata.yaml").exists()   # closed cleanly
    assert rec.count("/odom") == 1501


def test_ga_improves_a_bad_population_and_is_reproducible():
    from rmfc_ros.experiments.tuning import Evaluator, bounds, tune
    rng = np.random.default_rng(0)
    lo, hi = bounds("rmfc")
    # stiff and barely damped: K_ES near its upper bound, K_DI at its lower bound
    bad = [list(np.concatenate((hi[:6] * rng.uniform(0.9, 1.0, 6), lo[6:]))) for _ in range(6)]
    f0 = min(Evaluator(Flight(duration=10.0))(bad))
    r1 = tune(Flight(duration=10.0), generations=3, population=6, seed=7, initial=bad)
    r2 = tune(Flight(duration=10.0), generations=3, population=6, seed=7, initial=bad)
    assert r1["fitness"] < 0.8 * f0
    assert r1["best"] == r2["best"] and r1["history"] == r2["history"]
    assert all(b <= a for a, b in zip(r1["history"], r1["history"][1:]))   # elitism


def test_plots_come_from_the_bag_alone(short_bag, tmp_path):
    from rmfc_ros.experiments.plots import plot_bags
    drawn = plot_bags([short_bag], tmp_path)
    s = bag_series(short_bag)
    for name in ("figure3_errors.png", "figure4_inputs.png", "path_xy.png", f"disturbance_{short_bag.name}.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lab = short_bag.name
    x, y = drawn["figure3_errors.png"][f"1:{lab}"]            # y error, second panel
    np.testing.assert_array_equal(x, s["t"])
    np.testing.assert_array_equal(y, s["reference"][:, 1] - s["position"][:, 1])
    _, u1 = drawn["figure4_inputs.png"][f"0:{lab}"]
    np.testing.assert_array_equal(u1, s["cmd"][:, 0])
    _, est = drawn[f"disturbance_{lab}.png"]["0:estimate"]
    np.testing.assert_array_equal(est, s["estimate"][:, 0])
    # the 3D path and the attitude are the bag's; yaw against the trajectory's psi_r
    np.testing.assert_array_equal(np.array(drawn["path_3d.png"][f"0:{lab}"]), s["position"].T)
    _, theta = drawn["attitude.png"][f"1:{lab}"]
    np.testing.assert_array_equal(theta, np.degrees(s["q_true"][:, 4]))
    _, psi_r = drawn["attitude.png"][f"2:{lab} psi_r"]
    np.testing.assert_array_equal(psi_r, np.degrees(s["yaw_reference"]))
    # the layout's panes: thrust and torques each on their own axes (u2..u4 are 1e-2 N m, u1 4 N)
    panes = drawn["flight_view.png"]
    assert panes["Applied thrust u1 [N]"] == ["u1"] and panes["Applied torques u2-u4 [N m]"] == ["u2", "u3", "u4"]
    # the titles say what flew, as the nodes' statuses in the bag say it
    from rmfc_ros.experiments.plots import flown
    assert s["flight"] == {"controller": "rmfc", "scenario": "wind", "vehicle": "ardrone", "trajectory": "square"}
    assert flown([s]) == ": rmfc, scenario wind, vehicle ardrone"
    assert flown([s, {**s, "flight": {**s["flight"], "controller": "bs"}}]) == ": scenario wind, vehicle ardrone"


def test_the_animation_is_a_gif_of_the_flight_from_its_bag(short_bag, tmp_path):
    from PIL import Image

    from rmfc_ros.experiments.plots import plot_bags
    drawn = plot_bags([short_bag], tmp_path, animated=True)
    gif = tmp_path / f"flight_{short_bag.name}.gif"
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames == drawn[gif.name]["frames"] == 61    # 15 s, a frame per 0.25 s
        first = np.asarray(im.convert("RGB"))
        im.seek(60)
        last = np.asarray(im.convert("RGB"))
    assert not np.array_equal(first, last)      # the vehicle moved
