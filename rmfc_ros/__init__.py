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
"""rmfc_ros: R-MFC, backstepping and model-free control of a quadrotor on ROS 2 (README.md)."""
import os

# One OpenBLAS thread, unless the user says otherwise, set before any module imports numpy.
# The core's matrices are 6x6: a second BLAS thread buys nothing, and its handshake
# busy-waits (exec_blas_async_wait). At SCHED_FIFO two nodes' main threads spun there on
# both cores while the workers they waited for could not run: the stack never started
# (rmfc_ros.ros.realtime).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
