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
"""rosbag2 directories with one MCAP file (docs/architecture.md, "Bags"): what `ros2 bag record
-s mcap` of Jazzy writes -- profile ros2, one ros2msg schema per type, cdr messages, each
channel's offered QoS as a YAML string with Jazzy's infinite durations, a rosbag2
metadata record, and metadata.yaml version 8 (no YAML anchors; custom_data {str: str}).

BagWriter takes raw CDR bytes as rclpy hands them to a raw subscription; read_bag gives
them back decoded from the schema each bag carries (mcap_ros2's decoder, no rclpy: a bag
reads on a machine without ROS, and with message packages this installation lacks).
Schemas are built from the installed .msg files.
"""
from __future__ import annotations

import importlib
import json
import os
import re
import sys
import zlib
from pathlib import Path

import yaml
import zstandard
from mcap.exceptions import EndOfFile, InvalidMagic
from mcap.records import Channel, DataEnd, Footer, Message, Metadata, Schema, Statistics
from mcap.stream_reader import CRCValidationError, StreamReader
from mcap.writer import MCAP0_MAGIC as MCAP_MAGIC
from mcap.writer import CompressionType, Writer
from mcap_ros2.decoder import DecoderFactory

from rmfc_ros.core.validation import ConfigError

# the footer record: opcode (1), length (8), summary_start, summary_offset_start (8 each), summary_crc (4)
FOOTER_RECORD = 1 + 8 + 8 + 8 + 4

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
              "int32", "uint32", "int64", "uint64", "string", "wstring"}
SEPARATOR = "=" * 80


def _share_dirs() -> list[Path]:
    dirs = [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return dirs + [Path(sys.prefix) / "share"]


def _interface_file(type_name: str, ext: str) -> Path:
    pkg, _, name = type_name.split("/")
    for d in _share_dirs():
        p = d / pkg / "msg" / f"{name}.{ext}"
        if p.is_file():
            return p
    raise ConfigError(f"no {ext} file for {type_name} under {[str(d) for d in _share_dirs()]}")


def _field_types(text: str, pkg: str) -> list[str]:
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        ftype, rest = line.split(None, 1)
        if "=" in rest.split()[0] or (len(rest.split()) > 1 and rest.split()[1].startswith("=")):
            continue  # a constant
        base = re.sub(r"\[.*\]$", "", ftype)
        base = re.sub(r"<=\d+$", "", base)
        if base in PRIMITIVES:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        if "/" not in base:
            base = f"{pkg}/{base}"
        p, n = base.split("/")[0], base.split("/")[-1]
        out.append(f"{p}/msg/{n}")
    return out


def message_definition(type_name: str) -> str:
    """The ros2msg schema text of a type: its .msg then every nested type's, each after
    the 80 '=' separator line and 'MSG: pkg/Type' (the format rosbag2 and Foxglove read)."""
    seen, order = set(), []

    def visit(t):
        for dep in _field_types(_interface_file(t, "msg").read_text(), t.split("/")[0]):
            if dep not in seen:
                seen.add(dep)
                order.append(dep)
                visit(dep)

    visit(type_name)
    parts = [_interface_file(type_name, "msg").read_text().rstrip("\n")]
    for dep in order:
        pkg, _, name = dep.split("/")
        parts.append(f"{SEPARATOR}\nMSG: {pkg}/{name}\n" + _interface_file(dep, "msg").read_text().rstrip("\n"))
    return "\n".join(parts) + "\n"


def message_class(type_name: str):
    """The Python message class of 'pkg/msg/Type'."""
    pkg, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def type_hash(type_name: str) -> str:
    data = json.loads(_interface_file(type_name, "json").read_text())
    return next(h["hash_string"] for h in data["type_hashes"] if h["type_name"] == type_name)


METADATA_VERSION = 8          # rosbag2 Jazzy's BagMetadata::version
# rmw's infinite duration as Jazzy's rosbag2 writes it (int64 max ns as sec + nsec)
INFINITE = {"sec": 9223372036, "nsec": 854775807}


def qos_yaml(reliable: bool, transient_local: bool = False) -> str:
    """offered_qos_profiles as rosbag2 writes it: a YAML string of one profile (enum
    values as integers; history 3 = unknown and depth 0: what the graph tells of a
    publisher's offer)."""
    profile = [{"history": 3, "depth": 0, "reliability": 1 if reliable else 2,
                "durability": 1 if transient_local else 2, "deadline": dict(INFINITE), "lifespan": dict(INFINITE),
                "liveliness": 1, "liveliness_lease_duration": dict(INFINITE),
                "avoid_ros_namespace_conventions": False}]
    return _dump(profile).rstrip("\n")


class _Dumper(yaml.SafeDumper):
    """YAML as rosbag2 (yaml-cpp) writes it: no anchors or aliases, lists indented."""

    def ignore_aliases(self, data):
        return True

    def increase_indent(self, flow=False, indentless=False):
        return super().increase_indent(flow, False)


def _dump(data) -> str:
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, default_flow_style=False, width=1 << 30)


def check_new_bag(path) -> None:
    """ConfigError unless `path` can become a new bag directory: absent or empty, not a
    file, a name the filesystem takes."""
    p = Path(path)
    try:
        if p.exists() and not p.is_dir():
            raise ConfigError(f"bag path {p} is a file, not a directory")
        if p.exists() and any(p.iterdir()):
            raise ConfigError(f"bag directory {p} exists and is not empty")
        if any(len(part.encode()) > 255 for part in p.parts):
            raise ConfigError(f"bag path {p}: a name longer than 255 bytes")
    except OSError as e:
        raise ConfigError(f"bag path {p}: {e.strerror or e}") from None


class BagWriter:
    """Writes one rosbag2 directory. topics: {name: (type like 'nav_msgs/msg/Odometry',
    offered QoS string from qos_yaml)}. write(topic, cdr_bytes, log_time_ns); close() finishes the
    MCAP (summary, index, rosbag2 metadata record) and metadata.yaml. compress: zstd
    chunks (else uncompressed, what `ros2 bag record -s mcap` writes without a preset)."""

    def __init__(self, directory: str | Path, topics: dict[str, tuple[str, list]], compress: bool = True):
        self.dir = Path(directory)
        self.compression = CompressionType.ZSTD if compress else CompressionType.NONE
        try:
            self._open(topics)
        except OSError as e:   # a file in the way, read-only, full, a name too long
            raise ConfigError(f"cannot write the bag {self.dir}: {e.strerror or e}") from None

    def _open(self, topics) -> None:
        check_new_bag(self.dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.file = self.dir / f"{self.dir.name}_0.mcap"
        self._fh = open(self.file, "wb")
        # zstd chunks, as rosbag2's MCAP plugin writes them with its zstd presets (every
        # reader here reads them: rosbags, the mcap library, this module). 128 KiB, not
        # 1 MiB: closing a chunk stalls the write that fills it (measured uncompressed: max
        # 0.35 ms against 3.3 ms for 1 MiB, a missed realtime period's worth), and a
        # recorder killed outright loses at most the open chunk (~0.6 s of a run).
        # the data section's CRC too: a bit flipped outside every chunk (the rosbag2
        # metadata record) is found then, as the summary's CRC finds one in the statistics
        self._w = Writer(self._fh, chunk_size=128 * 1024, compression=self.compression, enable_data_crcs=True)
        self._w.start(profile="ros2", library="rmfc_ros")
        self.topics = topics
        self.counts = {t: 0 for t in topics}
        self._channels = {}
        schemas = {}      # one per type, shared by its topics
        for name, (tname, qos) in topics.items():
            if tname not in schemas:
                schemas[tname] = self._w.register_schema(name=tname, encoding="ros2msg",
                                                         data=message_definition(tname).encode())
            self._channels[name] = self._w.register_channel(
                topic=name, message_encoding="cdr", schema_id=schemas[tname],
                metadata={"offered_qos_profiles": qos, "topic_type_hash": type_hash(tname)})
        self._t0 = self._t1 = None
        self.closed = False
        self.custom_data = {}
        self._write_metadata()   # a killed recorder still leaves a bag readers can open
        self._fh.flush()         # and a full disk shows now, before the flight

    def write(self, topic: str, data: bytes, log_time_ns: int) -> None:
        seq = self.counts[topic]
        self._w.add_message(self._channels[topic], log_time=log_time_ns, data=bytes(data),
                            publish_time=log_time_ns, sequence=seq)
        self.counts[topic] = seq + 1
        self._t0 = log_time_ns if self._t0 is None else min(self._t0, log_time_ns)
        self._t1 = log_time_ns if self._t1 is None else max(self._t1, log_time_ns)

    def newest_ns(self) -> int:
        """Log time [ns] of the newest message written (0 before the first)."""
        return self._t1 or 0

    def _metadata(self) -> dict:
        """The rosbag2_bagfile_information mapping (BagMetadata, version 8)."""
        t0, t1 = self._t0 or 0, self._t1 or 0
        total = sum(self.counts.values())
        return {
            "version": METADATA_VERSION, "storage_identifier": "mcap",
            "duration": {"nanoseconds": t1 - t0},
            "starting_time": {"nanoseconds_since_epoch": t0},
            "message_count": total,
            "topics_with_message_count": [
                {"topic_metadata": {"name": n, "type": tn, "serialization_format": "cdr",
                                    "offered_qos_profiles": qos, "type_description_hash": type_hash(tn)},
                 "message_count": self.counts[n]} for n, (tn, qos) in self.topics.items()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.file.name],
            "files": [{"path": self.file.name, "starting_time": {"nanoseconds_since_epoch": t0},
                       "duration": {"nanoseconds": t1 - t0}, "message_count": total}],
            "custom_data": {str(k): str(v) for k, v in self.custom_data.items()} or None,
            "ros_distro": "jazzy"}

    def _write_metadata(self) -> str:
        """metadata.yaml; returns the inner mapping's YAML, what the MCAP record holds."""
        info = self._metadata()
        (self.dir / "metadata.yaml").write_text(_dump({"rosbag2_bagfile_information": info}))
        return _dump(info)

    def close(self, custom_data: dict | None = None) -> None:
        """Finish the MCAP and metadata.yaml; custom_data: {str: str} for metadata.yaml."""
        if self.closed:
            return
        self.closed = True
        self.custom_data.update(custom_data or {})
        text = self._write_metadata()   # final counts, in metadata.yaml and the MCAP record
        self._w.add_metadata("rosbag2", {"serialized_metadata": text})
        self._w.finish()
        self._fh.close()


def _mcap_files(path) -> list[Path]:
    """The files of a bag: those metadata.yaml lists (rosbag2's own list), else every
    .mcap of the directory in name order (a split bag without metadata), or the file."""
    p = Path(path)
    if not p.exists():
        raise ConfigError(f"{path} is not a bag: it does not exist")
    if not p.is_dir():
        return [p]
    meta = p / "metadata.yaml"
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            files = [p / f for f in info["relative_file_paths"]]
        except Exception:
            raise ConfigError(f"{meta}: not a rosbag2 metadata file") from None
        missing = [str(f) for f in files if not f.is_file()]
        if missing:
            raise ConfigError(f"{path}: metadata.yaml lists {missing}, which are not there")
        return files
    files = sorted(p.glob("*.mcap"))
    if not files:
        raise ConfigError(f"{path} is not a bag: no .mcap file")
    return files


def _is_bag_dir(d: Path) -> bool:
    return (d / "metadata.yaml").is_file() or any(d.glob("*.mcap"))


def bags_under(path) -> list[Path]:
    """[path] if it is a bag; else the bags directly under it (a fleet's root holds one per
    vehicle: uav1/, uav2/, ...), in name order; else the ConfigError _mcap_files gives."""
    p = Path(path)
    if p.is_dir() and not _is_bag_dir(p):
        found = sorted(d for d in p.iterdir() if d.is_dir() and _is_bag_dir(d))
        if found:
            return found
    _mcap_files(p)
    return [p]


def _read_file(f: Path, topics) -> tuple[list, bool, dict]:
    """(messages, complete, accounts) of one MCAP file, read front to back with every
    chunk's CRC, the data section's (where written) and the summary's checked: a CRC
    mismatch or a record that is not MCAP raises ConfigError; a file cut anywhere (a
    recorder killed outright, a disk that filled) gives every message of its complete
    chunks, and complete=False if the data section's end was never reached. accounts:
    what the file says of itself, {"messages": its Statistics' message count, "rosbag2":
    its rosbag2 metadata record's YAML text}, where it has them."""
    schemas, channels, out, accounts = {}, {}, [], {}
    complete = False
    with open(f, "rb") as fh:
        try:
            for r in StreamReader(fh, skip_magic=False, validate_crcs=True).records:
                if isinstance(r, Schema):
                    schemas[r.id] = r
                elif isinstance(r, Channel):
                    channels[r.id] = (r.topic, r.schema_id)
                elif isinstance(r, Message) and not complete:
                    if r.channel_id not in channels:
                        raise ConfigError(f"{f}: corrupt: a message of an unknown channel")
                    topic, sid = channels[r.channel_id]
                    if topics is None or topic in topics:
                        out.append((r.log_time, topic, schemas.get(sid), r.data))
                elif isinstance(r, Metadata) and r.name == "rosbag2":
                    accounts["rosbag2"] = r.metadata.get("serialized_metadata", "")
                elif isinstance(r, DataEnd):
                    complete = True       # the summary follows: its records are the index's
                elif isinstance(r, Statistics):
                    accounts["messages"] = r.message_count
                elif isinstance(r, Footer):
                    _check_summary(f, r)
        except CRCValidationError as e:
            raise ConfigError(f"{f}: corrupt: {e}") from None
        except zstandard.ZstdError as e:   # a cut chunk ends the file; one that does not decompress is damaged
            raise ConfigError(f"{f}: corrupt: a chunk does not decompress ({e})") from None
        except InvalidMagic:
            if complete:                  # the data section read whole, the summary or footer damaged
                raise ConfigError(f"{f}: corrupt: its summary does not end in the MCAP magic") from None
            raise ConfigError(f"{f} is not a readable MCAP bag (no MCAP magic)") from None
        except ConfigError:
            raise
        except Exception as e:   # a record cut or mangled mid-file: keep what came before
            if _finished(f):     # the writer closed it: not cut, damaged
                raise ConfigError(f"{f}: corrupt: a record that is not MCAP ({type(e).__name__})") from None
            if not complete and not out and not isinstance(e, EndOfFile):   # (complete: only the summary cut)
                raise ConfigError(f"{f} is not a readable MCAP bag ({type(e).__name__})") from None
    return out, complete, accounts


def _check_summary(f: Path, footer: Footer) -> None:
    """The footer's summary CRC (MCAP spec: every byte from the summary's start through
    the footer's summary_offset_start), where the writer set one: the summary holds the
    statistics and indexes a reader that seeks believes."""
    if not footer.summary_crc or not footer.summary_start:
        return
    with open(f, "rb") as fh:
        fh.seek(0, 2)
        footer_at = fh.tell() - len(MCAP_MAGIC) - FOOTER_RECORD
        fh.seek(footer.summary_start)
        covered = fh.read(footer_at + 1 + 8 + 8 + 8 - footer.summary_start)
    if zlib.crc32(covered) != footer.summary_crc:
        raise ConfigError(f"{f}: corrupt: its summary's CRC does not match (the statistics and index are damaged)")


def _finished(f: Path) -> bool:
    """Does the file end with the MCAP magic, as one its writer closed does (a file cut
    short, by a kill or a full disk, does not)?"""
    with open(f, "rb") as fh:
        fh.seek(0, 2)
        if fh.tell() < 2 * len(MCAP_MAGIC):
            return False
        fh.seek(-len(MCAP_MAGIC), 2)
        return fh.read() == MCAP_MAGIC


def _records(path, topics=None, truncated: list | None = None, problems: list | None = None) -> list:
    """(log_time_ns, topic, Schema record or None, cdr bytes) of every message of a bag,
    in log-time order (_read_file). problems, when every topic is read: filled with where
    the bag's own accounts of itself (metadata.yaml, each file's statistics and rosbag2
    record) disagree with what it holds (accounts_problems)."""
    out, accounts = [], []
    for f in _mcap_files(path):
        got, complete, said = _read_file(f, topics)
        if not complete and truncated is not None:
            truncated.append(str(f))
        accounts.append((f, got, said))
        out += got
    out.sort(key=lambda m: m[0])
    if problems is not None and topics is None:
        problems += accounts_problems(path, accounts)
    return out


def accounts_problems(path, accounts: list) -> list[str]:
    """Why a bag's accounts of itself are not what it holds: metadata.yaml's message
    counts (in all and per topic) against the messages read, each file's MCAP statistics
    against its own messages, and its rosbag2 metadata record against metadata.yaml. A
    bag whose files were cut short has no summary to compare; a bag without metadata.yaml
    (a split bag rosbag2 did not finish) is judged by its files alone."""
    out = []
    for f, got, said in accounts:
        if "messages" in said and said["messages"] != len(got):
            out.append(f"{f.name}'s statistics say {said['messages']} messages, it holds {len(got)}")
    meta = Path(path) / "metadata.yaml"
    if not meta.is_file():
        return out
    try:
        info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
        claimed = {t["topic_metadata"]["name"]: int(t["message_count"]) for t in info["topics_with_message_count"]}
        total = int(info["message_count"])
    except Exception:   # noqa: BLE001 -- any shape but rosbag2's
        return [*out, "metadata.yaml is not a rosbag2 metadata file"]
    held = {}
    for _, got, _ in accounts:
        for _, topic, _, _ in got:
            held[topic] = held.get(topic, 0) + 1
    n = sum(held.values())
    if total != n:
        out.append(f"metadata.yaml says {total} messages, the bag holds {n}")
    for topic in sorted(set(claimed) | set(held)):
        if claimed.get(topic, 0) != held.get(topic, 0):
            out.append(f"metadata.yaml says {claimed.get(topic, 0)} messages on {topic}, the bag holds "
                       f"{held.get(topic, 0)}")
    for f, _, said in accounts:
        if "rosbag2" in said:
            try:
                same = yaml.safe_load(said["rosbag2"]) == info
            except yaml.YAMLError:
                same = False
            if not same:
                out.append(f"{f.name}'s rosbag2 metadata record is not metadata.yaml's")
    return out


def bag_messages(path, topics=None, truncated: list | None = None):
    """(log_time_ns, topic, type name, cdr bytes) of every message of a rosbag2 MCAP
    directory or .mcap file, in log-time order (_read_file). The name of each file cut
    short is appended to `truncated`. A path that is not a bag, or a corrupt one, raises
    ConfigError."""
    return [(t, topic, schema.name if schema else "", data) for t, topic, schema, data in
            _records(path, topics, truncated)]


def read_bag(path: str | Path, topics=None, truncated: list | None = None,
             problems: list | None = None) -> dict[str, list]:
    """{topic: [(log_time_ns, message), ...]} of a rosbag2 MCAP directory or .mcap file,
    each message decoded from its channel's ros2msg schema (attributes as the ROS message's:
    msg.header.stamp.sec, ...). A topic without a schema is left out when every topic is
    read, and is a ConfigError when it is asked for. problems: as _records'."""
    out: dict[str, list] = {}
    decoders, factory = {}, DecoderFactory()
    for t, topic, schema, data in _records(path, topics, truncated, problems):
        if topic not in decoders:
            decoders[topic] = factory.decoder_for("cdr", schema) if schema is not None and schema.data else None
            if decoders[topic] is None and topics is not None:
                raise ConfigError(f"{path}: {topic} has no ros2msg schema to decode it with")
        if decoders[topic] is None:
            continue
        try:
            msg = decoders[topic](data)
        except Exception:   # noqa: BLE001 -- any decoding failure is a corrupt message
            name = schema.name if schema is not None else "message"
            raise ConfigError(f"{path}: corrupt: a {name} on {topic} does not deserialize") from None
        out.setdefault(topic, []).append((t, msg))
    return out
