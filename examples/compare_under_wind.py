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
"""R-MFC against backstepping under the paper's wind gust (eq. 38), with the Python API:
one flight each, then 20 paired flights on the batched core (flying mass and inertia drawn
within +-10 %, as the README's table does) and a Wilcoxon signed-rank test on them.

    python examples/compare_under_wind.py
"""
import numpy as np
from scipy.stats import wilcoxon

from rmfc_ros.api import Flight, fly, fly_batch

for law in ("rmfc", "bs"):
    log = fly(Flight(scenario="wind", controller=law))
    print(f"{law}: ISE={log.ise():.6g} m^2 s  ISCI={log.isci():.6g} N^2 s  "
          f"max |error|={np.abs(log.q_ref[:, :3] - log.q_true[:, :3]).max():.3f} m")

rng = np.random.default_rng(1)
draws = [{"mass_factor": rng.uniform(0.9, 1.1), "inertia_factor": rng.uniform(0.9, 1.1), "noise_seed": i}
         for i in range(20)]
ise = {law: fly_batch([Flight(scenario="wind", controller=law, draws=d) for d in draws]).ise
       for law in ("rmfc", "bs")}
for law, v in ise.items():
    print(f"{law}: median ISE over 20 drawn vehicles {np.median(v):.6g}")
wins, p = int(np.sum(ise["rmfc"] < ise["bs"])), wilcoxon(ise["rmfc"], ise["bs"]).pvalue
print(f"R-MFC better in {wins} of 20, Wilcoxon p={p:.2g}")
