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
"""What the tests do to the OS processes they start (helpers, not fixtures)."""
import math
import os
import signal
import subprocess
import time


def interrupt(p: subprocess.Popen, timeout: float = 5.0) -> float:
    """Ctrl-C to p's process group (it was started in its own session); the seconds until
    it exited, or math.inf when it had not after `timeout` s and was killed (SIGKILL to
    the group, waited for: nothing is left running)."""
    t0 = time.monotonic()
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGINT)
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        return math.inf
    return time.monotonic() - t0
