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
"""The statistics of `rmfc table` and `rmfc sweep`: every flight counted (a lost one as
+inf), the paired test, and its correction for the many tests of a table."""
import math

import numpy as np
import pytest

from rmfc_ros.experiments.stats import LOST_RMS_M, holm, lost, paired_p, quartiles, summarize
from rmfc_ros.experiments.table import _cell

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`


def flights(law, ises, diverged=(), seconds=40.0):
    return [{"controller": law, "scenario": "s", "run": i, "ise": v, "isci": 1.0, "diverged": i in diverged,
             "seconds": seconds} for i, v in enumerate(ises)]


def test_a_lost_flight_ranks_worst_in_the_paired_test():
    a = flights("rmfc", np.arange(1.0, 11.0))
    worse = flights("bs", np.arange(1.0, 11.0) + 0.5)
    one_lost = flights("bs", [math.nan] + list(np.arange(2.0, 11.0) + 0.5), diverged=(0,))
    assert paired_p(a, worse) == pytest.approx(0.001953125)   # 10 of 10 pairs one way: 2 / 2^10
    assert paired_p(a, one_lost) == paired_p(a, worse)
    assert paired_p(a, a) is None                              # every pair tied
    assert paired_p(a, flights("bs", [1.0, 2.0])) is None      # runs that do not pair
    # the lost flight's difference outranks all others: one lost against nine slightly better
    better_but_one = flights("bs", [1e9] + list(np.arange(2.0, 11.0) - 0.1), diverged=(0,))
    assert paired_p(a, better_but_one) == paired_p(a, flights("bs", [1e9] + list(np.arange(2.0, 11.0) - 0.1)))


def test_a_flight_that_flew_on_far_from_its_reference_is_lost():
    """The issue's case: ISE 1,149 m^2 s over 40 s (RMS 5.4 m) ended on time, not at 50 m
    of error, and was a cell's median; now it is lost, as is a flight that ended early."""
    far = {"ise": 1149.0, "seconds": 40.0, "diverged": False}
    assert lost(far)
    assert not lost({**far, "ise": 0.99 * LOST_RMS_M ** 2 * 40.0})
    assert lost({**far, "ise": 1.01 * LOST_RMS_M ** 2 * 40.0})
    assert lost({**far, "ise": 0.001, "diverged": True})
    assert lost({**far, "ise": math.nan})


def test_every_flight_is_in_the_median_a_lost_one_as_infinity():
    rows = flights("rmfc", [1.0, 2.0, 3.0, 4.0]) + flights("bs", [5.0, 1e-3, 7.0, 9.0], diverged=(1,))
    cells = {c["controller"]: c for c in summarize(rows, ("scenario", "controller"))}
    bs = cells["bs"]
    assert (bs["ise_q1"], bs["ise_median"], bs["ise_q3"]) == (6.5, 8.0, math.inf)   # 5, 7, 9, inf
    assert bs["diverged"] == 1 and bs["failure_rate"] == 0.25
    assert (cells["rmfc"]["ise_q1"], cells["rmfc"]["ise_median"], cells["rmfc"]["ise_q3"]) == (1.75, 2.5, 3.25)
    assert cells["rmfc"]["p_vs_rmfc"] is None and cells["bs"]["p_vs_rmfc"] == pytest.approx(0.125)
    assert _cell(bs).startswith("8 (6.5-∞), 1/4 lost")


def test_a_cell_more_than_half_lost_reads_lost():
    rows = flights("rmfc", [1.0, 2.0, 3.0]) + flights("bs", [1.0, 2.0, 3.0], diverged=(0, 2))
    bs = next(c for c in summarize(rows, ("scenario", "controller")) if c["controller"] == "bs")
    assert bs["ise_median"] == math.inf and bs["isci_median"] == math.inf
    assert _cell(bs) == "lost (2/3)"


def test_quartiles_match_numpy_without_infinities():
    v = np.random.default_rng(3).lognormal(size=17)
    assert quartiles(v) == pytest.approx(tuple(np.percentile(v, [25, 50, 75])), rel=1e-15)
    assert all(math.isnan(x) for x in quartiles([]))


def test_holm_bonferroni_adjusts_across_the_family():
    adjusted = holm([0.01, 0.04, 0.03, None])
    assert adjusted[3] is None
    assert adjusted[:3] == pytest.approx([0.03, 0.06, 0.06])   # 3 x 0.01; 2 x 0.03; max(0.04, 0.06)
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])        # capped at 1
    rows = flights("rmfc", np.arange(1.0, 11.0)) + flights("bs", np.arange(1.0, 11.0) + 0.5)
    rows += [{**r, "controller": "mfc", "ise": r["ise"] + 0.5 * (-1) ** r["run"]}
             for r in flights("x", np.arange(1.0, 11.0))]
    lines = {c["controller"]: c for c in summarize(rows, ("scenario", "controller"))}
    raw = [lines["bs"]["p_vs_rmfc"], lines["mfc"]["p_vs_rmfc"]]
    assert [lines["bs"]["p_holm"], lines["mfc"]["p_holm"]] == pytest.approx(holm(raw))
    assert lines["bs"]["p_holm"] == pytest.approx(2 * lines["bs"]["p_vs_rmfc"])


def _series(offset_m: float, rejected=None, n: int = 4001) -> dict:
    """A bag's series (score.bag_series' shape) of a 40 s flight `offset_m` off its reference."""
    t = np.arange(n) * 0.01
    ref = np.zeros((n, 3))
    ref[:, 0] = offset_m
    audit = {"rejected": rejected or {}, "complete": True, "problems": [], "foreign_commands": 0,
             "duplicate_stamps": {}}
    return {"t": t, "position": np.zeros((n, 3)), "reference": ref, "u1": np.full(n, 5.0), "audit": audit}


@pytest.mark.parametrize("offset, rejected, why", [
    (0.1, None, None),
    (1.5, None, "RMS position error 1.50 m, over the tables' 1 m"),
    (0.1, {"/controller_node": {"odom: stamp ahead of the clock": 2100}},
     "the gates of /controller_node refused 2100 messages in 4001 samples"),
    (0.1, {"/controller_node": {"cmd_wrench saturated: thrust": 4000}}, None)])
def test_rmfc_score_applies_the_tables_loss_rule(offset, rejected, why):
    """`ros2 param set /controller_node max_tilt 0.1` mid-flight gave ISE 680 m^2 s and a
    clean score, exit 0: the tables count such a flight lost, and so does rmfc score."""
    from rmfc_ros.experiments.score import score_line, score_series
    r = score_series(_series(offset, rejected), "bag")
    assert r["lost"] == ([why] if why else [])
    assert ("-- LOST: " + why in score_line(r)) if why else "LOST" not in score_line(r)
    assert lost({"diverged": False, "ise": r["ise"], "seconds": 40.0}) == (offset > LOST_RMS_M)
