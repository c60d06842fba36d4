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
"""The simulated vehicle: the true dynamics (dynamics, simulator, batch: numpy only) and
the plant node, wired from a flight supervisor (supervisor), the sample loop and a
stepper per time mode (stepping), a start gate (start_gate) and what it publishes
(outputs). docs/architecture.md, "The plant"."""
import rmfc_ros  # noqa: F401,E402 -- its process defaults (one BLAS thread) before numpy loads
