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
"""What RViz and Foxglove get: viz_node's topics in the bag, and the layout that shows them."""
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from rmfc_ros.bag.mcap_io import read_bag
from rmfc_ros.experiments.score import bag_series

LAYOUT = Path(__file__).resolve().parent.parent / "config" / "foxglove" / "rmfc_flight.json"


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.stack.inprocess import run_stack
    out = tmp_path_factory.mktemp("viz") / "wind"
    assert run_stack(Flight(scenario="wind", duration=12.0), out)["done"]
    return out


def _get(msg, dotted):
    for part in dotted.split("."):
        msg = getattr(msg, part)
    return msg


def layout_in_bags(layout: dict, bags) -> None:
    """Every pane of a Foxglove layout is placed, and every topic and field it shows is in
    the bags (a field: a float of the last message)."""
    panels = set()

    def walk(node):
        if isinstance(node, str):
            panels.add(node)
        else:
            walk(node["first"])
            walk(node["second"])
    walk(layout["layout"])
    assert panels == set(layout["configById"])
    wanted = {}
    for _pid, cfg in layout["configById"].items():
        for topic in cfg.get("topics", {}):
            wanted.setdefault(topic, [])
        for p in cfg.get("paths", []):
            topic, field = p["value"].split(".", 1)
            wanted.setdefault(topic, []).append(field)
    msgs = {}
    for b in bags:
        msgs.update({t: m for t, m in read_bag(b, topics=list(wanted)).items() if m})
    for topic, fields in wanted.items():
        assert msgs.get(topic), f"{topic} is not in the bags"
        for f in fields:
            assert isinstance(_get(msgs[topic][-1][1], f), float), (topic, f)


def rviz_in_bags(config: dict, bags) -> None:
    """Every topic an RViz config displays is in the bags with the type its display
    draws, and its fixed frame is a frame the bags' TF has."""
    kinds = {"rviz_default_plugins/Path": "Path", "rviz_default_plugins/MarkerArray": "MarkerArray"}
    manager = config["Visualization Manager"]
    shown = {d["Topic"]["Value"]: kinds[d["Class"]] for d in manager["Displays"] if "Topic" in d}
    msgs = {}
    for b in bags:
        msgs.update({t: m for t, m in read_bag(b, topics=[*shown, "/tf", "/tf_static"]).items() if m})
    for topic, kind in shown.items():
        assert msgs.get(topic) and type(msgs[topic][-1][1]).__name__ == kind, topic
    frames = {f for t in ("/tf", "/tf_static") for _, m in msgs.get(t, [])
              for tr in m.transforms for f in (tr.header.frame_id, tr.child_frame_id)}
    assert manager["Global Options"]["Fixed Frame"] in frames


def test_the_shipped_views_are_the_generated_ones():
    from rmfc_ros.stack.views import generated
    config = LAYOUT.parent.parent
    assert {f: (config / f).read_text() for f in generated()} == generated()


def test_the_foxglove_layout_and_rviz_config_show_topics_and_fields_the_bag_has(bag):
    layout_in_bags(json.loads(LAYOUT.read_text()), [bag])
    rviz_in_bags(yaml.safe_load((LAYOUT.parent.parent / "rviz" / "rmfc_flight.rviz").read_text()), [bag])


def test_the_tracking_error_is_reference_minus_odom_at_each_stamp(bag):
    s = bag_series(bag)
    err = read_bag(bag, topics=["/tracking_error"])["/tracking_error"]
    assert len(err) == len(s["t"])
    e = np.array([[m.vector.x, m.vector.y, m.vector.z] for _, m in err])
    np.testing.assert_array_equal(e, s["reference"] - s["position"])
    assert np.abs(e).max() > 1e-3           # the wind moves it: not a zero topic


def test_paths_and_markers_follow_the_flight(bag):
    d = read_bag(bag, topics=["/reference_path", "/flown_path", "/markers"])
    ref = d["/reference_path"]
    assert len(ref) == 1 and ref[0][1].header.frame_id == "odom"
    assert len(ref[0][1].poses) == 801                  # the whole 40 s square at 20 Hz
    flown = d["/flown_path"][-1][1].poses
    s = bag_series(bag)
    last = np.array([flown[-1].pose.position.x, flown[-1].pose.position.y, flown[-1].pose.position.z])
    assert 230 <= len(flown) <= 241 and np.linalg.norm(last - s["position"][-1]) < 0.05
    kinds = {mk.ns for _, arr in d["/markers"] for mk in arr.markers}
    assert kinds == {"vehicle", "thrust", "disturbance_estimate"}
    thrust = next(mk for mk in d["/markers"][-1][1].markers if mk.ns == "thrust")
    length = np.linalg.norm([thrust.points[1].x - thrust.points[0].x, thrust.points[1].y - thrust.points[0].y,
                             thrust.points[1].z - thrust.points[0].z])
    assert length == pytest.approx(0.05 * s["cmd"][-1, 0], rel=0.05)   # THRUST_SCALE x u1 of about then
