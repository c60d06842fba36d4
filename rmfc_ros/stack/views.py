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
"""The Foxglove layouts and RViz configs shipped in config/, one vehicle and a fleet, made
from one description of what a flight shows (`make params` writes them, `make lint`
checks they are current, test_viz.py checks each against recorded bags).

One vehicle: fixed frame odom, the topics at the root. A fleet (FLEET: uav1..uav3, as
fleet.launch.py n:=3 and config/fleets/mixed.yaml name them): fixed frame world (viz_node
places each vehicle's odom frame there on /tf_static), every vehicle's paths and markers
in the 3D view, a line per vehicle in each plot.
"""
from __future__ import annotations

import json

import yaml

FLEET = ("uav1", "uav2", "uav3")
# the plots of a flight: (id, title, [(topic, field, label)]); thrust and torques apart,
# since u2..u4 (about 0.01 N m) vanish on u1's 4 N axis
PLOTS = (
    ("errors", "Tracking error (reference - odom) [m]",
     [("tracking_error", f"vector.{a}", a) for a in "xyz"]),
    ("thrust", "Applied thrust u1 [N]", [("ground_truth/cmd_wrench", "wrench.force.z", "u1")]),
    ("torques", "Applied torques u2-u4 [N m]",
     [("ground_truth/cmd_wrench", f"wrench.torque.{a}", f"u{k}") for k, a in zip((2, 3, 4), "xyz")]),
    ("estimate", "Disturbance: estimate dF^ vs applied (position rows) [m/s^2]",
     [(t, f"accel.linear.{a}", f"{who} {a}") for a in "xz"
      for t, who in (("disturbance", "dF^"), ("ground_truth/disturbance", "applied"))]),
)
# the 3D view: (topic, kind, colour)
SCENE = (("reference_path", "path", "#222222ff"), ("flown_path", "path", "#e0522bff"), ("markers", "markers", None))
RVIZ_CLASS = {"path": "rviz_default_plugins/Path", "markers": "rviz_default_plugins/MarkerArray"}


def _topic(ns: str, topic: str) -> str:
    return f"/{ns}/{topic}" if ns else f"/{topic}"


def foxglove_layout(namespaces=("",)) -> dict:
    """A Foxglove Studio layout (File > Import layout) for the bags of these vehicles."""
    fleet = namespaces != ("",)
    scene = {}
    for ns in namespaces:
        for topic, kind, colour in SCENE:
            scene[_topic(ns, topic)] = ({"visible": True, "type": "line", "gradient": [colour, colour],
                                         "lineWidth": 0.02 if topic == "flown_path" else 0.015}
                                        if kind == "path" else {"visible": True})
    config = {"3D!flight": {
        "cameraState": {"distance": 12 if fleet else 9, "perspective": True, "phi": 55, "thetaOffset": 40,
                        "targetOffset": [1, 1, 1], "target": [0, 0, 0], "targetOrientation": [0, 0, 0, 1],
                        "fovy": 45, "near": 0.1, "far": 500},
        "followMode": "follow-none", "followTf": "world" if fleet else "odom", "scene": {"enableStats": False},
        "topics": scene,
        "layers": {"grid": {"layerId": "foxglove.Grid", "instanceId": "grid", "label": "Grid", "visible": True,
                            "frameLocked": True, "size": 10, "divisions": 10}}}}
    for pid, title, lines in PLOTS:
        config[f"Plot!{pid}"] = {
            "title": title, "showLegend": True, "legendDisplay": "floating", "xAxisVal": "timestamp",
            "isSynced": True,
            "paths": [{"value": f"{_topic(ns, topic)}.{field}", "enabled": True, "timestampMethod": "headerStamp",
                       "label": f"{ns} {label}" if fleet else label}
                      for ns in namespaces for topic, field, label in lines]}
    plots = [f"Plot!{pid}" for pid, _, _ in PLOTS]
    column = plots[-1]
    for m, pid in enumerate(reversed(plots[:-1]), start=2):     # m panels in this column: 1/m each
        column = {"direction": "column", "first": pid, "second": column, "splitPercentage": round(100 / m)}
    return {"configById": config, "globalVariables": {}, "userNodes": {}, "playbackConfig": {"speed": 1},
            "layout": {"direction": "row", "first": "3D!flight", "second": column, "splitPercentage": 55}}


def rviz_config(namespaces=("",)) -> dict:
    """An RViz 2 config (rviz2 -d FILE): TF, the reference and flown paths and markers."""
    fleet = namespaces != ("",)
    displays = [{"Class": "rviz_default_plugins/Grid", "Name": "Grid", "Enabled": True, "Cell Size": 1,
                 "Plane Cell Count": 10, "Reference Frame": "<Fixed Frame>"},
                {"Class": "rviz_default_plugins/TF", "Name": "TF", "Enabled": True, "Show Names": True,
                 "Marker Scale": 0.5}]
    for ns in namespaces:
        for topic, kind, colour in SCENE:
            d = {"Class": RVIZ_CLASS[kind], "Name": f"{ns} {topic}".strip(), "Enabled": True,
                 "Topic": {"Value": _topic(ns, topic), "Depth": 5, "History Policy": "Keep Last",
                           "Reliability Policy": "Reliable",
                           "Durability Policy": "Transient Local" if topic == "reference_path" else "Volatile"}}
            if kind == "path":
                d.update({"Color": ", ".join(str(int(colour[i:i + 2], 16)) for i in (1, 3, 5)),
                          "Line Style": "Lines", "Buffer Length": 1})
            displays.append(d)
    return {"Panels": [{"Class": "rviz_common/Displays", "Name": "Displays"},
                       {"Class": "rviz_common/Time", "Name": "Time"}],
            "Visualization Manager": {
                "Class": "", "Displays": displays, "Enabled": True,
                "Global Options": {"Fixed Frame": "world" if fleet else "odom", "Frame Rate": 30,
                                   "Background Color": "48; 48; 48"},
                "Tools": [{"Class": "rviz_default_plugins/MoveCamera"}, {"Class": "rviz_default_plugins/Select"}],
                "Views": {"Current": {"Class": "rviz_default_plugins/Orbit", "Distance": 12 if fleet else 8,
                                      "Focal Point": {"X": 1, "Y": 1, "Z": 1}, "Pitch": 0.6, "Yaw": 0.8},
                          "Saved": None}},
            "Window Geometry": {"Height": 900, "Width": 1400}}


def generated() -> dict[str, str]:
    """config/ path -> the text this module makes for it."""
    out = {}
    for name, namespaces in (("rmfc_flight", ("",)), ("rmfc_fleet", FLEET)):
        out[f"foxglove/{name}.json"] = json.dumps(foxglove_layout(namespaces), indent=2) + "\n"
        out[f"rviz/{name}.rviz"] = yaml.safe_dump(rviz_config(namespaces), sort_keys=False)
    return out
