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
"""The statistics of `rmfc table` and `rmfc sweep`: medians, IQR and the paired test."""
import math

import numpy as np
import pytest

from rmfc_ros.experiments.stats import paired_p, summarize


def flights(law, ises, diverged=()):
    return [{"controller": law, "scenario": "s", "run": i, "ise": v, "isci": 1.0, "diverged": i in diverged}
            for i, v in enumerate(ises)]


def test_a_diverged_flight_ranks_worst_in_the_paired_test():
    a = flights("rmfc", np.arange(1.0, 11.0))
    worse = flights("bs", np.arange(1.0, 11.0) + 0.5)
    one_lost = flights("bs", [math.nan] + list(np.arange(2.0, 11.0) + 0.5), diverged=(0,))
    assert paired_p(a, worse) == pytest.approx(0.001953125)   # 10 of 10 pairs one way: 2 / 2^10
    assert paired_p(a, one_lost) == paired_p(a, worse)
    assert paired_p(a, a) is None                              # every pair tied
    assert paired_p(a, flights("bs", [1.0, 2.0])) is None      # runs that do not pair


def test_summary_leaves_diverged_flights_out_of_the_median_and_counts_them():
    rows = flights("rmfc", [1.0, 2.0, 3.0, 4.0]) + flights("bs", [5.0, 1e6, 7.0, 9.0], diverged=(1,))
    cells = {c["controller"]: c for c in summarize(rows, ("scenario", "controller"))}
    assert cells["bs"]["ise_median"] == 7.0 and cells["bs"]["diverged"] == 1
    assert cells["bs"]["failure_rate"] == 0.25
    assert (cells["rmfc"]["ise_q1"], cells["rmfc"]["ise_median"], cells["rmfc"]["ise_q3"]) == (1.75, 2.5, 3.25)
    assert cells["rmfc"]["p_vs_rmfc"] is None and cells["bs"]["p_vs_rmfc"] == pytest.approx(0.125)
