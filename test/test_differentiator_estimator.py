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
import numpy as np
import pytest

from rmfc_ros.core.control.laws.mfc import MFC, MFCGains
from rmfc_ros.core.control.laws.rmfc import RMFC, RMFCGains
from rmfc_ros.core.estimation.differentiator import (
    Differentiator,
    first_derivative_weights,
    known_kernel,
    second_derivative_weights,
)
from rmfc_ros.core.estimation.estimator import DisturbanceEstimator
from rmfc_ros.core.model import NominalModel
from rmfc_ros.core.rotations import thrust_direction
from rmfc_ros.core.trajectories.base import Reference
from rmfc_ros.core.vehicles import load_vehicle

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

Ts = 0.01


@pytest.mark.parametrize("N", [5, 11, 21, 31])
def test_exact_on_quadratics_and_cubics_with_delay(N):
    d = Differentiator(N, Ts, 1)
    h = N // 2
    for k in range(3 * N):
        t = k * Ts
        qd, qdd = d.update([0.3 + 1.5 * t - 2.0 * t ** 2 + 0.7 * t ** 3])
    tc = t - h * Ts   # the estimate belongs to the window centre
    assert d.delay == pytest.approx(h * Ts)
    assert qdd[0] == pytest.approx(-4.0 + 6 * 0.7 * tc, abs=1e-6)
    # on a quadratic, q' is exact too (at the centre)
    d = Differentiator(N, Ts, 1)
    for k in range(2 * N):
        t = k * Ts
        qd, qdd = d.update([0.3 + 1.5 * t - 2.0 * t ** 2])
    assert qd[0] == pytest.approx(1.5 - 4.0 * (t - h * Ts), abs=1e-9)
    assert qdd[0] == pytest.approx(-4.0, abs=1e-6)


@pytest.mark.parametrize("N", [5, 7, 11, 31, 51])
@pytest.mark.parametrize("Ts", [0.01, 0.002])
def test_the_closed_form_weights_are_savitzky_golays(N, Ts):
    """The module's closed forms are scipy's quadratic Savitzky-Golay weights at the window
    centre, sample order (savgol_coeffs, use="dot"), to rounding."""
    from scipy.signal import savgol_coeffs
    for deriv, w in ((1, first_derivative_weights(N, Ts)), (2, second_derivative_weights(N, Ts))):
        ref = savgol_coeffs(N, 2, deriv=deriv, delta=Ts, use="dot")
        np.testing.assert_allclose(w, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("N", [5, 11, 31])
def test_known_kernel_reproduces_zoh_acceleration(N):
    rng = np.random.default_rng(N)
    a = rng.normal(size=N - 1)                   # acceleration held over each interval
    q, v = [0.0], 0.0
    for ak in a:
        q.append(q[-1] + v * Ts + 0.5 * ak * Ts ** 2)
        v += ak * Ts
    d = Differentiator(N, Ts, 1)
    for x in q:
        _, qdd = d.update([x])
    kern = known_kernel(N, Ts)
    assert kern.sum() == pytest.approx(1.0)
    assert qdd[0] == pytest.approx(kern @ a, rel=1e-9, abs=1e-9)


def test_literal_rmfc_equals_ipd_with_alpha_b_plus_kappa():
    """docs/paper/READING.md: with eq. 8 literal, R-MFC is iPD with alpha = Bc + kappa, step by step."""
    model = NominalModel(load_vehicle().model_params())
    kappa = 3.0 * model.input_gain
    alpha = model.input_gain + kappa
    K = dict(K_ES=(20.0,) * 6, K_DI=(5.0,) * 6)
    rmfc = RMFC(model, RMFCGains(kappa=tuple(kappa), **K), estimator_mode="literal")
    ipd = MFC(model, MFCGains(K_P=K["K_ES"], K_D=K["K_DI"], alpha_scale=tuple(alpha / model.input_gain)),
              estimator_mode="mfc_literal")
    e1 = DisturbanceEstimator(model, Ts, (11, 11), "literal", kappa=kappa)
    e2 = DisturbanceEstimator(model, Ts, (11, 11), "mfc_literal", alpha=alpha)
    rng = np.random.default_rng(1)
    c1 = c2 = None
    for k in range(300):
        t = k * Ts
        q = np.array([0.1 * np.sin(t), 0.2 * t, 1 + 0.05 * t ** 2, 0.05 * np.sin(3 * t), -0.03 * t, 0.01])
        qd = np.array([0.1 * np.cos(t), 0.2, 0.1 * t, 0.15 * np.cos(3 * t), -0.03, 0.0]) + 0.01 * rng.normal(size=6)
        ref = Reference(t, np.array([0.5, 0.5, 1.0]), np.zeros(3), np.zeros(3))
        c1 = rmfc.compute(q, qd, ref, e1.update(q, qd, c1))
        c2 = ipd.compute(q, qd, ref, e2.update(q, qd, c2))
        np.testing.assert_allclose(c1, c2, rtol=1e-9, atol=1e-9)


def test_aligned_estimate_recovers_a_constant_disturbance():
    """A plant q'' = F + Bc u + dF driven by ZOH inputs: the aligned estimate is dF."""
    model = NominalModel(load_vehicle().model_params())
    est = DisturbanceEstimator(model, Ts, (11, 11), "aligned")
    dF = np.array([0.3, -0.2, 0.5, 1.0, -2.0, 0.4])
    q, v = np.zeros(6), np.zeros(6)
    rng = np.random.default_rng(2)
    cmd = None
    for _k in range(100):
        out = est.update(q, v, cmd)
        cmd = np.array([4.2 + 0.1 * rng.normal(), 0.001 * rng.normal(), 0.0, 0.0])
        # attitude rows first (they do not depend on the thrust), then the thrust vector
        # held between the two attitudes, as the estimator assumes
        a = model.drift(v) + dF
        a[3:] += model.input_gain[3:] * cmd[1:]
        eta_next = q[3:] + v[3:] * Ts + 0.5 * a[3:] * Ts ** 2
        u = est.applied_input(cmd, thrust_direction(q[3:]), thrust_direction(eta_next))
        a[:3] += model.input_gain[:3] * u[:3]
        q = q + v * Ts + 0.5 * a * Ts ** 2
        v = v + a * Ts
    np.testing.assert_allclose(out, dF, atol=1e-6)
