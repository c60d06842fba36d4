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
"""The `rmfc` command: its commands are in commands.py. main() is the console script:
Ctrl-C during its imports (numpy, matplotlib, rclpy: a second or two) prints one line and
exits 130, as it does once a command runs; Python would print a traceback. Output into a
pipe whose reader left (`rmfc list | head`) ends quietly, exit 141, as other tools do."""
from __future__ import annotations

import os
import signal
import sys

from rmfc_ros.core.validation import ConfigError  # no numpy: the handler below covers the heavy imports


def _interrupted_at_start(signum, frame) -> None:
    os.write(2, b"rmfc: interrupted\n")
    os._exit(130)


def main(argv=None) -> int:
    previous = signal.signal(signal.SIGINT, _interrupted_at_start)
    try:
        from rmfc_ros.cli import commands  # deferred: what the handler above covers
    except ConfigError as e:     # a plug-in file the registries refuse: one line naming it
        print(f"rmfc: error: {e}", file=sys.stderr)
        return 2
    signal.signal(signal.SIGINT, previous)
    try:
        return commands.main(argv)
    except ConfigError as e:     # a plug-in refused while the parser's choices are read
        print(f"rmfc: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:      # `rmfc list | head`: the reader left; what it read is all it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), 1)    # no second error at exit's flush
        return 141               # 128 + SIGPIPE, as a shell reports it
