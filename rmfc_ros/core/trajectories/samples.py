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
"""A trajectory from time-stamped samples (a CSV file with the header t,x,y,z[,yaw], or a
YAML list `samples: [[t, x, y, z(, yaw)], ...]`), through a clamped cubic spline (zero
velocity at both ends), so velocity and acceleration are the spline's derivatives."""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rmfc_ros.core.trajectories.base import Reference, Trajectory
from rmfc_ros.core.validation import ConfigError


def read_csv(path: Path) -> tuple:
    """Rows of a CSV of samples as a tuple of (t, x, y, z, yaw) tuples."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(line for line in f if line.strip() and not line.startswith("#")))
    except OSError as e:
        raise ConfigError(f"trajectory file {path}: {e.strerror}") from None
    if not rows or [c.strip() for c in rows[0][:4]] != ["t", "x", "y", "z"]:
        raise ConfigError(f"trajectory file {path}: the first row must be the header t,x,y,z[,yaw]")
    with_yaw = len(rows[0]) > 4 and rows[0][4].strip() == "yaw"
    out = []
    for n, r in enumerate(rows[1:], 2):
        try:
            v = [float(c) for c in r]
        except ValueError:
            raise ConfigError(f"trajectory file {path}, line {n}: not numbers: {','.join(r)}") from None
        if len(v) != (5 if with_yaw else 4):
            raise ConfigError(f"trajectory file {path}, line {n}: {len(v)} columns, expected "
                              f"{5 if with_yaw else 4}")
        out.append(tuple(v) if with_yaw else tuple(v) + (0.0,))
    return tuple(out)


@dataclass(frozen=True)
class SampledTrajectory(Trajectory):
    """samples: ((t [s], x, y, z [m], yaw [rad]), ...) with increasing t; duration: the
    last t unless given (after it the last sample is held)."""

    KIND = "samples"
    samples: tuple = ((0.0, 0.0, 0.0, 0.0, 0.0), (5.0, 0.0, 0.0, 1.0, 0.0))
    duration: float = 0.0

    def __post_init__(self):
        rows = [tuple(r) + ((0.0,) if len(r) == 4 else ()) for r in self.samples]
        if len(rows) < 2 or any(len(r) != 5 for r in rows):
            raise ConfigError("samples must hold at least 2 rows of t, x, y, z[, yaw]")
        a = np.array(rows, dtype=float)
        if not np.isfinite(a).all():
            raise ConfigError("samples must be finite numbers")
        if np.any(np.diff(a[:, 0]) <= 0):
            raise ConfigError("samples: the times must increase")
        object.__setattr__(self, "_t", a[:, 0])
        from scipy.interpolate import CubicSpline  # deferred: 0.35 s of every node's start-up, for CSV flights only
        object.__setattr__(self, "_spline", CubicSpline(a[:, 0], a[:, 1:], bc_type="clamped"))
        if not self.duration:
            object.__setattr__(self, "duration", float(a[-1, 0]))

    def sample(self, t: float) -> Reference:
        tc = min(max(t, float(self._t[0])), float(self._t[-1]))
        s = self._spline
        p, v, a = s(tc), s(tc, 1), s(tc, 2)
        if tc != t:
            v, a = np.zeros(4), np.zeros(4)
        return Reference(t, p[:3], v[:3], a[:3], float(p[3]), float(v[3]), float(a[3]))

    @classmethod
    def from_csv(cls, path: Path) -> "SampledTrajectory":
        return cls(samples=read_csv(path))
