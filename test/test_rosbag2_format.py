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
"""Bags as rosbag2 Jazzy writes them, and the reader on bags rosbag2 itself wrote
(../shared/ros2-tools/reference-bags: a split bag without metadata.yaml among them)."""
from pathlib import Path

import pytest
import yaml

from rmfc_ros.bag.mcap_io import bag_messages, read_bag

REFERENCE = Path(__file__).resolve().parent.parent.parent / "shared" / "ros2-tools" / "reference-bags"
JAZZY = REFERENCE / "bag_with_topics_and_service_events"     # metadata version 8, written by Jazzy's rosbag2


@pytest.fixture(scope="module")
def reference():
    if not JAZZY.is_dir():
        pytest.skip(f"no rosbag2 reference bags at {REFERENCE} (../shared/ros2-tools)")
    return REFERENCE


@pytest.fixture(scope="module")
def ours(tmp_path_factory):
    from rmfc_ros.core.flight import Flight
    from rmfc_ros.stack.inprocess import run_stack
    bag = tmp_path_factory.mktemp("bags") / "ours"
    assert run_stack(Flight(scenario="payload", duration=1.0), bag)["done"]
    return bag


def _info(bag: Path) -> dict:
    return yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]


def _shape(x):
    """The keys of a mapping, recursively, and of a list's first element."""
    if isinstance(x, dict):
        return {k: _shape(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_shape(x[0])] if x else []
    return type(x).__name__ if x is not None else None


def test_the_reader_opens_every_bag_rosbag2_wrote(reference):
    for meta in sorted(reference.rglob("metadata.yaml")):
        info = _info(meta.parent)
        got = bag_messages(meta.parent)
        counts = {}
        for _, topic, _, _ in got:
            counts[topic] = counts.get(topic, 0) + 1
        want = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
        assert counts == {t: n for t, n in want.items() if n}, meta.parent.name
        assert [t for t, *_ in got] == sorted(t for t, *_ in got)        # log-time order across files
    talker = read_bag(reference / "talker", topics=["/topic"])["/topic"]
    assert [m.data for _, m in talker][:2] == ["Hello, world! 0", "Hello, world! 1"]


def test_a_split_bag_without_metadata_reads_whole_and_in_order(reference):
    bag = reference / "reindex_test_bags" / "multiple_files"
    assert not (bag / "metadata.yaml").exists() and len(list(bag.glob("*.mcap"))) == 3
    got = read_bag(bag)["/chatter"]
    stamps = [t for t, _ in got]
    assert len(got) == 3177 and stamps == sorted(stamps)


def test_our_metadata_has_the_shape_and_encodings_of_jazzys(reference, ours):
    mine, theirs = _info(ours), _info(JAZZY)
    assert mine["version"] == theirs["version"] == 8
    shape = _shape(mine)
    shape["custom_data"] = None if theirs["custom_data"] is None else shape["custom_data"]
    assert shape == _shape(theirs)
    assert all(isinstance(k, str) and isinstance(v, str) for k, v in mine["custom_data"].items())
    text = (ours / "metadata.yaml").read_text()
    assert "&" not in text and "*" not in text                            # no YAML anchors or aliases
    for t in mine["topics_with_message_count"] + theirs["topics_with_message_count"]:
        qos = t["topic_metadata"]["offered_qos_profiles"]
        assert isinstance(qos, str)                                       # a YAML string, as rosbag2 writes it
        profile = yaml.safe_load(qos)[0]
        assert profile["deadline"] == profile["lifespan"] == {"sec": 9223372036, "nsec": 854775807}
        assert set(profile) == set(yaml.safe_load(theirs["topics_with_message_count"][0]["topic_metadata"]
                                                  ["offered_qos_profiles"])[0])
    assert mine["duration"]["nanoseconds"] == 1_000_000_000               # the flight's, in sim time


def test_our_mcap_records_are_rosbag2s(reference, ours):
    from mcap.records import Channel, Metadata, Schema
    from mcap.stream_reader import StreamReader

    def records(f):
        out = {"schemas": [], "channels": [], "metadata": []}
        for r in StreamReader(open(f, "rb")).records:
            if isinstance(r, Schema):
                out["schemas"].append(r)
            elif isinstance(r, Channel):
                out["channels"].append(r)
            elif isinstance(r, Metadata):
                out["metadata"].append(r)
        return out

    mine, theirs = records(next(ours.glob("*.mcap"))), records(next(JAZZY.glob("*.mcap")))
    for rec in (mine, theirs):
        names = [s.name for s in rec["schemas"]]
        assert len(set(names)) == len({s.id for s in rec["schemas"]})     # one schema per type
        assert {s.encoding for s in rec["schemas"]} == {"ros2msg"}
        assert {frozenset(c.metadata) for c in rec["channels"]} == {frozenset({"offered_qos_profiles",
                                                                               "topic_type_hash"})}
        meta = [yaml.safe_load(m.metadata["serialized_metadata"]) for m in rec["metadata"] if m.name == "rosbag2"]
        assert meta and meta[-1]["version"] == 8 and "topics_with_message_count" in meta[-1]
    assert yaml.safe_load(mine["metadata"][-1].metadata["serialized_metadata"]) == _info(ours)
