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
"""The recorder's bookkeeping without ROS (rmfc_ros.bag.record): a sample is written when
its last message arrives, gaps in per-sample stamps are counted, and a failed write is
counted, not fatal; the bag reads back with an independent reader (rosbags)."""
import struct
from collections import Counter

import pytest
from rosbags.rosbag2 import Reader

from rmfc_ros.bag.mcap_io import BagWriter, qos_yaml
from rmfc_ros.bag.record import FLUSH_AT, Recording, stamp_of

pytestmark = pytest.mark.core      # starts no ROS node: `make test-fast`

TS = 10_000_000


def cdr_stamp(ns: int, payload: bytes = b"\0" * 24) -> bytes:
    """A little-endian CDR message that starts with a header stamp (a Clock's layout)."""
    return b"\x00\x01\x00\x00" + struct.pack("<iI", ns // 10 ** 9, ns % 10 ** 9) + payload


def test_samples_are_written_at_their_last_message_and_gaps_counted(tmp_path):
    clock = ("rosgraph_msgs/msg/Clock", qos_yaml(True))
    writer = BagWriter(tmp_path / "bag", {"/clock": clock, "/last": clock})
    counts, errors = Counter(), []
    rec = Recording(writer, TS, ["/clock", "/last"], "/last", lambda r, n=1: counts.update({r: n}), errors.append)
    for done, k in enumerate((0, 1, 2, 5, 6)):      # samples 3 and 4 never came
        assert rec.add("/clock", cdr_stamp(k * TS)) is None
        assert rec.count("/clock") == done          # held until its sample is complete
        assert rec.add("/last", cdr_stamp(k * TS)) == k * TS
        assert rec.count("/clock") == rec.count("/last") == done + 1
    assert rec.gaps == {"/clock": 2, "/last": 2}
    assert counts == {"samples missing on /clock": 2, "samples missing on /last": 2} and not errors
    writer.close({})
    with Reader(tmp_path / "bag") as r:
        stamps = [t for _, t, _ in r.messages()]
    assert stamps == sorted(stamps) and len(stamps) == 10 and stamps[-1] == 6 * TS


def test_one_stray_stamp_ahead_counts_as_one_and_a_real_gap_as_its_samples():
    """warn mode lets a foreign /clock at +1000 s through to the bag: counted as 100,005
    samples missing before; now one stamp off the timeline. A gap the timeline goes on
    from (samples 3-4 lost) is still its samples."""
    counts = Counter()
    rec = Recording(BagWriter.__new__(BagWriter), TS, ["/clock"], "/last", lambda r, n=1: counts.update({r: n}),
                    print)
    rec.writer.counts = {}
    for k in (0, 1, 2, 100_002, 3, 4, 7, 8):
        rec.track("/clock", k * TS)
    assert rec.gaps == {"/clock": 2}
    assert +counts == {"samples missing on /clock": 2, "stamps off the timeline on /clock": 1}


def test_a_failed_write_is_counted_and_the_rest_dropped(tmp_path):
    class FullDisk:
        counts = {}

        def write(self, topic, data, ns):
            raise OSError(28, "No space left on device")
    counts, errors = Counter(), []
    rec = Recording(FullDisk(), TS, ["/a"], "/a", lambda r, n=1: counts.update({r: n}), errors.append)
    rec.add("/a", cdr_stamp(0))
    rec.add("/a", cdr_stamp(TS))
    assert rec.write_error.startswith("No space left on device at t=0.00 s") and len(errors) == 1
    assert counts["messages not recorded (write error)"] == 2


def test_messages_without_a_sample_end_are_written_in_batches():
    class Disk:
        counts = {}

        def __init__(self):
            self.written = []

        def write(self, topic, data, ns):
            self.written.append(ns)
    disk = Disk()
    rec = Recording(disk, TS, [], "/never", lambda *a: None, lambda *a: None)
    for k in range(FLUSH_AT - 1):
        rec.add("/odom", cdr_stamp(k * TS))
    assert disk.written == []
    rec.add("/odom", cdr_stamp(FLUSH_AT * TS))
    assert len(disk.written) == FLUSH_AT and stamp_of(cdr_stamp(7 * TS)) == 7 * TS


def test_the_audit_judges_sources_and_the_realtime_budget():
    """What `rmfc score` makes of the recorder's list of publishers and the plant's counters."""
    import json

    from rmfc_ros.experiments.score import audit
    stamps = [k * 10_000_000 for k in range(600)]
    plant = {"outcome": "completed", "samples": "600", "period": "0.01"}
    status = {"/plant_node": (0, "ok", plant), "/controller_node": (0, "ok", {})}
    clean = {"rmfc.publishers": json.dumps({"/cmd_wrench": {"at_once": 1, "nodes": ["/controller_node"]},
                                            "/diagnostics": {"at_once": 2, "nodes": ["/controller_node",
                                                                                     "/plant_node"]}})}
    assert audit(stamps, status, clean, False, {})["complete"]
    two = {"rmfc.publishers": json.dumps({"/cmd_wrench": {"at_once": 2, "nodes": ["/attacker", "/controller_node"]}})}
    assert audit(stamps, status, two, False, {})["problems"] == [
        "/cmd_wrench had 2 publishers at once (/attacker, /controller_node): whose samples these are is not known"]
    forger = {"rmfc.publishers": json.dumps({"/diagnostics": {"at_once": 3, "nodes": ["/attacker", "/plant_node"]}})}
    problems = audit(stamps, status, forger, False, {})["problems"]
    assert "/attacker published diagnostics with no status of its own" in problems[0]
    late = {**status, "/plant_node": (0, "ok", {**plant, "late_commands": "590", "overruns": "3"})}
    assert audit(stamps, late, clean, False, {})["problems"] == [
        "590 of 600 commands came after the next tick (realtime budget 5%)"]
