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
"""rmfc plot: the paper's Figure 3 (x, y, z tracking errors) and Figure 4 (u1..u4) style
PNGs, the x-y path against the square, and dF^ against the disturbance the plant applied --
all from bags alone. plot_bags returns, per figure, the series it drew (read back from the
matplotlib lines), so a test can compare them with the bag."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rmfc_ros.bag.mcap_io import read_bag  # noqa: E402
from rmfc_ros.experiments.score import bag_series, vehicle_series  # noqa: E402

AXES = ("x", "y", "z", "phi", "theta", "psi")


def _lines(fig) -> dict:
    return {f"{i}:{ln.get_label()}": (ln.get_xdata(), ln.get_ydata())
            for i, ax in enumerate(fig.axes) for ln in ax.get_lines() if not ln.get_label().startswith("_")}


def _save_time_panels(fig, axes, ylabels, title, path) -> dict:
    """Label a column of time-series panels, save the PNG, return what was drawn."""
    for ax, name in zip(axes, ylabels):
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("Time [s]")
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    drawn = _lines(fig)
    plt.close(fig)
    return drawn


def _vehicle_label(bag, ns: str) -> str:
    """A vehicle's name in legends and file names: its bag's, with the namespace where the
    bag's name does not already say it (uav2/ holds /uav2)."""
    name = Path(bag).name
    return name if ns.strip("/") in ("", name) else f"{name}{ns}".replace("/", "_")


def plot_bags(bags, out, labels=None) -> dict:
    """The figures of `bags`, one line per vehicle (every vehicle of a fleet's bags), or
    one per bag with `labels` (single-vehicle bags). Returns {file: what it drew}."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bag_labels = labels or [Path(b).name for b in bags]
    if labels:
        series = [bag_series(b) for b in bags]
    else:
        found = [(b, ns, s) for b in bags for ns, s in vehicle_series(b)]
        labels = [_vehicle_label(b, ns) for b, ns, _ in found]
        series = [s for _, _, s in found]
    drawn = {}

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for s, lab in zip(series, labels):
        e = s["reference"] - s["position"]
        for i, ax in enumerate(axes):
            ax.plot(s["t"], e[:, i], label=lab, lw=0.9)
    drawn["figure3_errors.png"] = _save_time_panels(fig, axes, [f"Error {n} [m]" for n in AXES[:3]],
                                                    "Tracking errors (Figure 3)", out / "figure3_errors.png")

    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    for s, lab in zip(series, labels):
        for i, ax in enumerate(axes):
            ax.plot(s["t"], s["cmd"][:, i], label=lab, lw=0.9)
    drawn["figure4_inputs.png"] = _save_time_panels(
        fig, axes, ["Thrust u1 [N]", "u2 [N m]", "u3 [N m]", "u4 [N m]"],
        "Control inputs (Figure 4)", out / "figure4_inputs.png")

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(series[0]["reference"][:, 0], series[0]["reference"][:, 1], "k--", label="reference", lw=1)
    for s, lab in zip(series, labels):
        ax.plot(s["position"][:, 0], s["position"][:, 1], label=lab, lw=0.9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "path_xy.png", dpi=110)
    drawn["path_xy.png"] = _lines(fig)
    plt.close(fig)

    for s, lab in zip(series, labels):
        if s["estimate"] is None or s["true_disturbance"] is None:
            continue
        fig, axes = plt.subplots(3, 2, figsize=(9, 7), sharex=True)
        for i, ax in enumerate(axes.T.flat):
            ax.plot(s["t"], s["true_disturbance"][:, i], "k", lw=1, label="applied")
            ax.plot(s["t"], s["estimate"][:, i], lw=0.8, label="estimate")
            ax.set_ylabel(AXES[i] + (" [m/s²]" if i < 3 else " [rad/s²]"))
            ax.grid(alpha=0.3)
        axes[0, 0].legend(fontsize=7)
        fig.suptitle(f"{lab}: estimated vs applied disturbance")
        fig.tight_layout()
        name = f"disturbance_{lab}.png"
        fig.savefig(out / name, dpi=110)
        drawn[name] = _lines(fig)
        plt.close(fig)
    for b, lab in zip(bags, bag_labels):   # what the Foxglove layout shows, where the bag has it
        name = f"flight_view_{lab}.png" if len(bags) > 1 else "flight_view.png"
        if flight_view(b, out / name) is not None:
            drawn[name] = {}
    return drawn


LAYOUT_TOPICS = ("/reference_path", "/flown_path", "/markers", "/tracking_error", "/ground_truth/cmd_wrench",
                 "/disturbance", "/ground_truth/disturbance")


def flight_view(bag, path) -> dict | None:
    """The panes of config/foxglove/rmfc_flight.json drawn from the bag's own view topics
    (viz_node's): the 3D paths with the thrust arrows, the tracking error, the applied
    inputs and the estimate against the applied disturbance. None for a bag without them."""
    d = read_bag(bag, topics=list(LAYOUT_TOPICS))    # one read; a topic without messages is absent
    if not {"/reference_path", "/flown_path", "/tracking_error"} <= set(d):
        return None

    def xyz(poses):
        return np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in poses])

    def series(topic, *fields):
        msgs = d.get(topic, [])
        t = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for _, m in msgs])
        vals = [np.array([_field(m, f) for _, m in msgs]) for f in fields]
        return t, vals

    fig = plt.figure(figsize=(12, 7))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ref, flown = xyz(d["/reference_path"][-1][1].poses), xyz(d["/flown_path"][-1][1].poses)
    ax3.plot(*ref.T, "k--", lw=1, label="/reference_path")
    ax3.plot(*flown.T, color="#e0522b", lw=1.2, label="/flown_path")
    for _, arr in d.get("/markers", [])[::40]:        # the thrust arrow every 4 s
        for mk in arr.markers:
            if mk.ns == "thrust":
                a, b = mk.points
                ax3.plot([a.x, b.x], [a.y, b.y], [a.z, b.z], color="#1f5fbf", lw=1)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.legend(fontsize=7)
    ax3.set_title("3D (odom frame): paths, thrust markers", fontsize=9)
    panes = [("/tracking_error", ("vector.x", "vector.y", "vector.z"), "tracking error [m]"),
             ("/ground_truth/cmd_wrench", ("wrench.force.z", "wrench.torque.x", "wrench.torque.y",
                                           "wrench.torque.z"), "applied u1 [N], u2-u4 [N m]")]
    for i, (topic, fields, title) in enumerate(panes):
        ax = fig.add_subplot(3, 2, 2 * i + 2)
        t, vals = series(topic, *fields)
        for f, v in zip(fields, vals):
            ax.plot(t, v, lw=0.8, label=f)
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=6, ncol=4)
        ax.grid(alpha=0.3)
    ax = fig.add_subplot(3, 2, 6)
    for topic, color in (("/ground_truth/disturbance", "k"), ("/disturbance", "#1f5fbf")):
        if topic in d:
            t, (x, z) = series(topic, "accel.linear.x", "accel.linear.z")
            ax.plot(t, x, color=color, lw=0.8, label=f"{topic} x")
            ax.plot(t, z, color=color, lw=0.8, ls="--", label=f"{topic} z")
    ax.set_title("disturbance: estimate vs applied [m/s²]", fontsize=9)
    ax.set_xlabel("time [s]")
    ax.legend(fontsize=6, ncol=2)
    ax.grid(alpha=0.3)
    fig.suptitle(f"{Path(bag).name}: the panes of config/foxglove/rmfc_flight.json, from the bag")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return {"reference_path": ref, "flown_path": flown}


def _field(msg, dotted: str):
    for part in dotted.split("."):
        msg = getattr(msg, part)
    return msg
