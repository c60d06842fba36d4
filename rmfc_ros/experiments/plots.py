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
PNGs, the x-y and 3D paths against the reference, the attitude, dF^ against the
disturbance the plant applied, the Foxglove layout's panes, and (animate) a GIF of the
flight -- all from bags alone. plot_bags returns, per figure, the series it drew (read back
from the matplotlib lines), so a test can compare them with the bag."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rmfc_ros.bag.mcap_io import read_bag  # noqa: E402
from rmfc_ros.core.rotations import rotation  # noqa: E402
from rmfc_ros.experiments.score import bag_series, vehicle_series  # noqa: E402
from rmfc_ros.stack.views import PLOTS  # noqa: E402

AXES = ("x", "y", "z", "phi", "theta", "psi")


def _lines(fig) -> dict:
    return {f"{i}:{ln.get_label()}": (ln.get_xdata(), ln.get_ydata())
            for i, ax in enumerate(fig.axes) for ln in ax.get_lines() if not ln.get_label().startswith("_")}


def _save_time_panels(fig, axes, ylabels, title, path) -> dict:
    """Label a column of time-series panels, save the PNG, return what was drawn. The
    legend goes beside the top panel, where it covers no data."""
    for ax, name in zip(axes, ylabels):
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("Time [s]")
    if len(axes[0].get_lines()) > 1:
        axes[0].legend(fontsize=7, loc="lower left", bbox_to_anchor=(0.0, 1.02), ncol=4, frameon=False)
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


def flown(series: list) -> str:
    """What the figures show, for their titles: the law, scenario and vehicle the bags'
    nodes said flew, where every series agrees on it ("" when they say nothing)."""
    parts = []
    for key, what in (("controller", ""), ("scenario", "scenario "), ("vehicle", "vehicle ")):
        values = {s.get("flight", {}).get(key) for s in series}
        if len(values) == 1 and None not in values:
            parts.append(what + values.pop())
    return ": " + ", ".join(parts) if parts else ""


def plot_bags(bags, out, labels=None, animated: bool = False) -> dict:
    """The figures of `bags`, one line per vehicle (every vehicle of a fleet's bags), or
    one per bag with `labels` (single-vehicle bags); with `animated`, a GIF per vehicle.
    Returns {file: what it drew}."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bag_labels = labels or [Path(b).name for b in bags]
    if labels:
        series = [bag_series(b) for b in bags]
    else:
        found = [(b, ns, s) for b in bags for ns, s in vehicle_series(b)]
        labels = [_vehicle_label(b, ns) for b, ns, _ in found]
        series = [s for _, _, s in found]
    drawn, what = {}, flown(series)

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for s, lab in zip(series, labels):
        e = s["reference"] - s["position"]
        for i, ax in enumerate(axes):
            ax.plot(s["t"], e[:, i], label=lab, lw=0.9)
    drawn["figure3_errors.png"] = _save_time_panels(fig, axes, [f"Error {n} [m]" for n in AXES[:3]],
                                                    f"Tracking errors (Figure 3){what}", out / "figure3_errors.png")

    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    for s, lab in zip(series, labels):
        for i, ax in enumerate(axes):
            ax.plot(s["t"], s["cmd"][:, i], label=lab, lw=0.9)
    drawn["figure4_inputs.png"] = _save_time_panels(
        fig, axes, ["Thrust u1 [N]", "u2 [N m]", "u3 [N m]", "u4 [N m]"],
        f"Control inputs (Figure 4){what}", out / "figure4_inputs.png")

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(series[0]["reference"][:, 0], series[0]["reference"][:, 1], "k--", label="reference", lw=1)
    for s, lab in zip(series, labels):
        ax.plot(s["position"][:, 0], s["position"][:, 1], label=lab, lw=0.9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out / "path_xy.png", dpi=110)
    drawn["path_xy.png"] = _lines(fig)
    plt.close(fig)

    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    for s, lab in zip(series, labels):
        ax.plot(*s["reference"].T, "--", color="0.4", lw=0.8, label=f"{lab} reference")
        ax.plot(*s["position"].T, lw=1.1, label=lab)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"3D path (odom frame){what}")
    fig.tight_layout()
    fig.savefig(out / "path_3d.png", dpi=110)
    drawn["path_3d.png"] = {f"0:{ln.get_label()}": tuple(ln.get_data_3d()) for ln in ax.get_lines()}
    plt.close(fig)

    # roll and pitch flown (their reference eta_r is the controller's own, not on the wire)
    # and yaw against the trajectory's psi_r
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for s, lab in zip(series, labels):
        for i, ax in enumerate(axes):
            ax.plot(s["t"], np.degrees(s["q_true"][:, 3 + i]), label=lab, lw=0.9)
        axes[2].plot(s["t"], np.degrees(s["yaw_reference"]), "k--", lw=0.8, label=f"{lab} psi_r")
    drawn["attitude.png"] = _save_time_panels(fig, axes, ["phi [deg]", "theta [deg]", "psi [deg]"],
                                              f"Attitude, yaw against its reference{what}", out / "attitude.png")

    for s, lab in zip(series, labels):
        if s["estimate"] is None or s["true_disturbance"] is None:
            continue
        fig, axes = plt.subplots(3, 2, figsize=(9, 7), sharex=True)
        for i, ax in enumerate(axes.T.flat):
            ax.plot(s["t"], s["true_disturbance"][:, i], "k", lw=1, label="applied")
            ax.plot(s["t"], s["estimate"][:, i], lw=0.8, label="estimate")
            ax.set_ylabel(AXES[i] + (" [m/s²]" if i < 3 else " [rad/s²]"))
            ax.grid(alpha=0.3)
        axes[0, 0].legend(fontsize=8)
        for ax in axes[-1]:
            ax.set_xlabel("Time [s]")
        fig.suptitle(f"{lab}: estimated vs applied disturbance{flown([s])}")
        fig.tight_layout()
        name = f"disturbance_{lab}.png"
        fig.savefig(out / name, dpi=110)
        drawn[name] = _lines(fig)
        plt.close(fig)
    if animated:
        for s, lab in zip(series, labels):
            name = f"flight_{lab}.gif"
            drawn[name] = {"frames": animate(s, lab, out / name)}
    for b, lab in zip(bags, bag_labels):   # what the Foxglove layout shows, where the bag has it
        name = f"flight_view_{lab}.png" if len(bags) > 1 else "flight_view.png"
        view = flight_view(b, out / name)
        if view is not None:
            drawn[name] = view["panes"]
    return drawn


LAYOUT_TOPICS = ("/reference_path", "/flown_path", "/markers", "/tracking_error", "/ground_truth/cmd_wrench",
                 "/disturbance", "/ground_truth/disturbance")


def flight_view(bag, path) -> dict | None:
    """The panes of config/foxglove/rmfc_flight.json (stack.views) drawn from the bag's own
    view topics (viz_node's): the 3D paths with the thrust arrows, then each plot of
    views.PLOTS on its own axes (returned as "panes": title -> labels). None for a bag
    without them."""
    topics = {"/reference_path", "/flown_path", "/markers", *(f"/{t}" for _, _, lines in PLOTS for t, _, _ in lines)}
    d = read_bag(bag, topics=sorted(topics))    # one read; a topic without messages is absent
    if not {"/reference_path", "/flown_path", "/tracking_error"} <= set(d):
        return None

    def xyz(poses):
        return np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in poses])

    fig = plt.figure(figsize=(12, 8))
    grid = fig.add_gridspec(len(PLOTS), 2)
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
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
    ax3.legend(fontsize=7, loc="upper left")
    ax3.set_title("3D (odom frame): paths, thrust markers", fontsize=9)
    panes = {}
    for i, (_, title, lines) in enumerate(PLOTS):
        ax = fig.add_subplot(grid[i, 1])
        panes[title] = [label for _, _, label in lines]
        for topic, field, label in lines:
            msgs = d.get(f"/{topic}", [])
            t = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for _, m in msgs])
            ax.plot(t, np.array([_field(m, field) for _, m in msgs]), lw=0.8, label=label)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("time [s]", fontsize=8)
        ax.legend(fontsize=8, ncol=4, loc="lower left", bbox_to_anchor=(1.0, 0.0), frameon=False)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{Path(bag).name}: the panes of config/foxglove/rmfc_flight.json, from the bag")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return {"reference_path": ref, "flown_path": flown, "panes": panes}


def animate(series: dict, label: str, path, step: float = 0.25, fps: int = 20) -> int:
    """A GIF of one vehicle's flight from its bag series: the vehicle (its arms, rotated by
    the flown attitude) moving along the flown path, the reference dashed, a frame every
    `step` s of sim time. Returns the number of frames."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    t, pos, q = series["t"], series["position"], series["q_true"]
    ks = np.searchsorted(t, np.arange(t[0], t[-1] + 1e-9, step))
    ks = ks[ks < len(t)]
    span = np.ptp(np.vstack((pos, series["reference"])), 0).max() or 1.0
    arm = 0.06 * span
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*series["reference"].T, "k--", lw=0.7)
    trail, = ax.plot([], [], [], color="#e0522b", lw=1.2)
    body = [ax.plot([], [], [], color="#1f5fbf", lw=2.5)[0] for _ in range(2)]
    lo, hi = np.vstack((pos, series["reference"])).min(0), np.vstack((pos, series["reference"])).max(0)
    centre = 0.5 * (lo + hi)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - 0.6 * span, c + 0.6 * span)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    title = ax.set_title(label)

    def frame(i):
        k = ks[i]
        trail.set_data_3d(*pos[: k + 1].T)
        R = rotation(q[k, 3:6])
        for line, axis in zip(body, np.eye(3)[:2]):
            ends = pos[k] + np.outer([-arm, arm], R @ axis)
            line.set_data_3d(*ends.T)
        title.set_text(f"{label}  t = {t[k]:.2f} s")
        return [trail, *body, title]

    FuncAnimation(fig, frame, frames=len(ks), blit=False).save(str(path), writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(ks)


def _field(msg, dotted: str):
    for part in dotted.split("."):
        msg = getattr(msg, part)
    return msg
