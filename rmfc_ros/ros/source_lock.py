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
"""A subscription that takes its messages from one publisher, identified by its GID.

rclpy hands a callback neither the publisher's GID nor, on the EventsExecutor, any
message info, and a stream such as cmd_wrench must not be taken from whichever node
answers first. So SingleSource keeps two subscriptions on the topic:
- a raw rclpy subscription (the doorbell): it delivers every message, as any
  subscription does;
- a twin that no executor sees, read with rcl_take_serialized_message (ctypes into the
  librcl that rclpy itself loaded), which fills in rmw_message_info_t and so the
  publisher's GID (the same 16 bytes `ros2 topic info -v` and
  Node.get_publishers_info_by_topic show). It only says who sent each message: a
  doorbell message is attributed to the GID of the twin's message with the same bytes.
A twin copy a few microseconds behind is waited for briefly. A twin that never gets a
message (it matched its writer later than the doorbell did: volatile durability loses
what came before) leaves the message to the graph: the sole publisher of the
topic, else it is refused as unattributed. Measured: a lockstep flight whose first
messages reached only the doorbells stalled at sample 0 in 1 run of 4 across processes
when the twin alone delivered.

The source is the publisher of the first message `callback` accepts (callback returns
True); messages of any other publisher are counted as foreign and never delivered, and
each new foreign publisher is warned about once. Attributed is the mechanism alone: every
message with its publisher's GID (the recorder binds each diagnostics status name to the
publisher that first sent it).

The ctypes structures mirror Jazzy's rmw/types.h. check_layout() proves the mirror
against the running rmw once per process, before the first SingleSource: a message it
publishes itself must come back with the GID the graph shows for its publisher; if not,
the node refuses to start with one line (SourceLockUnavailable). To be removed once
rclpy hands a subscription callback its message info (the publisher GID).
"""
from __future__ import annotations

import ctypes
import os
import time
from collections import OrderedDict, deque
from itertools import count

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.type_support import check_for_type_support

from rmfc_ros.ros.health import endpoint_name

GID_SIZE = 16   # RMW_GID_STORAGE_SIZE in Jazzy's rmw/types.h
# twin copies kept for attribution: more than a topic's queue depth (LOOP_QOS 100)
ATTRIBUTION_MEMORY = 256


class _Allocator(ctypes.Structure):
    _fields_ = [("allocate", ctypes.c_void_p), ("deallocate", ctypes.c_void_p),
                ("reallocate", ctypes.c_void_p), ("zero_allocate", ctypes.c_void_p),
                ("state", ctypes.c_void_p)]


class _SerializedMessage(ctypes.Structure):   # rcutils_uint8_array_t
    _fields_ = [("buffer", ctypes.POINTER(ctypes.c_uint8)), ("buffer_length", ctypes.c_size_t),
                ("buffer_capacity", ctypes.c_size_t), ("allocator", _Allocator)]


class _Gid(ctypes.Structure):
    _fields_ = [("implementation_identifier", ctypes.c_char_p), ("data", ctypes.c_uint8 * GID_SIZE)]


class _MessageInfo(ctypes.Structure):          # rmw_message_info_t
    _fields_ = [("source_timestamp", ctypes.c_int64), ("received_timestamp", ctypes.c_int64),
                ("publication_sequence_number", ctypes.c_uint64),
                ("reception_sequence_number", ctypes.c_uint64),
                ("publisher_gid", _Gid), ("from_intra_process", ctypes.c_bool)]


_LIBS = {}
_CHECKED = {}         # rmw implementation -> None (layout proven) or why it is not
_CHECK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
_checks = count()


class SourceLockUnavailable(ValueError):
    """The ctypes mirror of rmw_message_info_t does not match the running rmw."""


def _libs():
    if not _LIBS:
        rcl, rcutils = ctypes.CDLL("librcl.so"), ctypes.CDLL("librcutils.so")
        rcutils.rcutils_get_default_allocator.restype = _Allocator
        rcutils.rcutils_uint8_array_init.argtypes = [ctypes.POINTER(_SerializedMessage), ctypes.c_size_t,
                                                     ctypes.POINTER(_Allocator)]
        rcutils.rcutils_uint8_array_fini.argtypes = [ctypes.POINTER(_SerializedMessage)]
        # the message info as a plain pointer: check_layout may hand it another layout to refute
        rcl.rcl_take_serialized_message.argtypes = [ctypes.c_void_p, ctypes.POINTER(_SerializedMessage),
                                                    ctypes.c_void_p, ctypes.c_void_p]
        _LIBS.update(rcl=rcl, rcutils=rcutils)
    return _LIBS["rcl"], _LIBS["rcutils"]


def _take(sub, buf, info):
    """(cdr bytes, publisher gid) of a raw subscription's next message, or None."""
    rcl = _libs()[0]
    with sub:
        rc = rcl.rcl_take_serialized_message(sub.pointer, ctypes.byref(buf), ctypes.byref(info), None)
    if rc != 0:      # RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing there
        return None
    return ctypes.string_at(buf.buffer, buf.buffer_length), bytes(info.publisher_gid.data)


def _new_buffer() -> _SerializedMessage:
    rcutils = _libs()[1]
    buf = _SerializedMessage()
    alloc = rcutils.rcutils_get_default_allocator()
    if rcutils.rcutils_uint8_array_init(ctypes.byref(buf), 0, ctypes.byref(alloc)) != 0:
        raise RuntimeError("cannot allocate a serialized message buffer")
    return buf


def check_layout(node, msg_type, timeout: float = 2.0) -> None:
    """Prove the ctypes layout against the running rmw (module doc), once per process:
    publish one message on a private topic, take it through a twin, and compare the GID
    the twin reports with the graph's. SourceLockUnavailable (one line) if they differ."""
    rmw = _rclpy.rclpy_get_rmw_implementation_identifier()
    if rmw not in _CHECKED:
        _CHECKED[rmw] = _loopback(node, msg_type, timeout)
    if _CHECKED[rmw] is not None:
        raise SourceLockUnavailable(_CHECKED[rmw])


def _loopback(node, msg_type, timeout: float, info_type=_MessageInfo) -> str | None:
    topic = f"/_rmfc/source_lock_check_{os.getpid()}_{next(_checks)}"
    pub = node.create_publisher(msg_type, topic, _CHECK_QOS)
    twin = _rclpy.Subscription(node.handle, msg_type, topic, _CHECK_QOS.get_c_qos_profile())
    buf, info = _new_buffer(), info_type()
    try:
        pub.publish(msg_type())
        end = time.monotonic() + timeout
        got = graph = None
        while time.monotonic() < end and (got is None or graph is None):
            got = got or _take(twin, buf, info)
            graph = graph or [bytes(i.endpoint_gid) for i in node.get_publishers_info_by_topic(topic)]
            time.sleep(0.005)
        if got is None:
            return f"source lock: no loopback message on {topic} within {timeout} s: cannot check the rmw layout"
        if got[1] not in (graph or []):
            return (f"source lock: this rmw's rmw_message_info_t does not match the layout source_lock.py "
                    f"mirrors (publisher GID {got[1].hex()} not in the graph's {[g.hex() for g in graph or []]}); "
                    "refusing to start rather than misattribute commands")
        return None
    finally:
        twin.destroy_when_not_in_use()
        node.destroy_publisher(pub)
        _libs()[1].rcutils_uint8_array_fini(ctypes.byref(buf))


class Attributed:
    """Subscribe `on_message(cdr bytes, publisher GID or None)` to `topic`: every message
    with the GID of its publisher (module doc), None where none can be named (the twin
    missed it and the topic has several publishers). patience [s]: how long a doorbell
    message waits for the twin's copy (a rare wait). wanted(cdr bytes) -> bool: which
    messages to attribute at all (default every one); the others come with None at once.
    kwargs go to the doorbell's create_subscription (event callbacks)."""

    def __init__(self, node, msg_type, topic: str, qos, on_message, patience: float = 1e-3, wanted=None,
                 **kwargs):
        self.node, self.msg_type, self.on_message, self.wanted = node, msg_type, on_message, wanted
        self._tries = max(1, int(round(patience / 50e-6)))
        self.topic = topic
        self._senders = OrderedDict()   # cdr bytes -> GIDs of the twin's copies not yet matched
        self._rcl, _ = _libs()
        check_for_type_support(msg_type)
        check_layout(node, msg_type)
        self._twin = _rclpy.Subscription(node.handle, msg_type, topic, qos.get_c_qos_profile())
        self._buf = _new_buffer()
        self._info = _MessageInfo()
        self._buf_ref, self._info_ref = ctypes.byref(self._buf), ctypes.byref(self._info)
        self._rcl_take = self._rcl.rcl_take_serialized_message
        self.doorbell = node.create_subscription(msg_type, topic, self._ring, qos, raw=True, **kwargs)

    def _take(self):
        """(cdr bytes, publisher gid) of the twin's next message, or None."""
        with self._twin:
            rc = self._rcl_take(self._twin.pointer, self._buf_ref, self._info_ref, None)
        if rc != 0:      # RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing there
            return None
        return ctypes.string_at(self._buf.buffer, self._buf.buffer_length), bytes(self._info.publisher_gid.data)

    def _ring(self, data) -> None:
        data = bytes(data)
        if self.wanted is not None and not self.wanted(data):
            self.on_message(data, None)
            return
        gid = self._attribute(data)
        if gid is None:      # the twin's copy a few microseconds behind the doorbell's
            for _ in range(self._tries):
                time.sleep(50e-6)
                if (gid := self._attribute(data)) is not None:
                    break
            else:
                gid = self._sole_publisher()
        self.on_message(data, gid)

    def _attribute(self, data: bytes):
        """The GID of the twin's copy of `data`, or None. Takes from the twin only as far
        as that copy (it is usually the first there: one take a message); the copies
        taken before it wait in _senders for their own doorbell."""
        q = self._senders.get(data)
        while not q:
            got = self._take()
            if got is None:
                return None
            if got[0] == data:
                return got[1]
            self._senders.setdefault(got[0], deque()).append(got[1])
            while len(self._senders) > ATTRIBUTION_MEMORY:      # copies no doorbell asked for
                self._senders.popitem(last=False)
            q = self._senders.get(data)
        gid = q.popleft()
        if not q:
            del self._senders[data]
        return gid

    def _sole_publisher(self):
        infos = self.node.get_publishers_info_by_topic(self.doorbell.topic_name)
        return bytes(infos[0].endpoint_gid) if len(infos) == 1 else None

    def publisher_name(self, gid: bytes) -> str:
        for info in self.node.get_publishers_info_by_topic(self.doorbell.topic_name):
            if bytes(info.endpoint_gid) == gid:
                return endpoint_name(info)
        return "a publisher no longer in the graph"

    def publisher_count(self) -> int:
        """Publishers matched with both subscriptions: a sample sent before the twin
        matched never reaches it (volatile durability), so a loop must not start before."""
        return min(self.doorbell.get_publisher_count(), self._twin.get_publisher_count())

    def destroy(self) -> None:
        if self._twin is not None:
            self._twin.destroy_when_not_in_use()
            self._twin = None
            _libs()[1].rcutils_uint8_array_fini(ctypes.byref(self._buf))


class SingleSource(Attributed):
    """Subscribe `callback(msg) -> bool` to `topic`, from one publisher (module doc).

    foreign: messages of other publishers (counted, dropped); unattributed: messages no
    publisher could be named for (counted, dropped). source: the GID (bytes) of the
    publisher taken, None until the first accepted message (or the owner sets it)."""

    def __init__(self, node, msg_type, topic: str, qos, callback):
        self.callback = callback
        self.source = None
        self.foreign = 0
        self.unattributed = 0
        self._warned = set()
        super().__init__(node, msg_type, topic, qos, self._deliver)

    def _deliver(self, data: bytes, gid) -> None:
        if gid is None:
            self.unattributed += 1
            if self.unattributed == 1:
                self.node.get_logger().warn(f"{self.topic}: a message no publisher can be named for "
                                            "(two publishers, the twin missed it): refused")
            return
        if self.source is not None and gid != self.source:
            self.foreign += 1
            if gid not in self._warned:
                self._warned.add(gid)
                self.node.get_logger().warn(
                    f"{self.topic}: ignoring messages of a second publisher "
                    f"({self.publisher_name(gid)}); the source is {self.publisher_name(self.source)}")
            return
        if self.callback(deserialize_message(data, self.msg_type)) and self.source is None:
            self.source = gid
