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
"""The source lock's ctypes mirror of rmw_message_info_t is proven against the running rmw
before it names any publisher: a loopback message must come back with the GID the graph
shows for its publisher, and a wrong layout is refused in one line."""
import ctypes

import pytest
import rclpy
from geometry_msgs.msg import WrenchStamped

from rmfc_ros.ros import source_lock
from rmfc_ros.ros.qos import LOOP_QOS


@pytest.fixture
def node():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    n = rclpy.create_node("lock_check", context=ctx)
    yield n
    n.destroy_node()
    rclpy.shutdown(context=ctx)


def test_the_layout_matches_the_running_rmw(node):
    assert source_lock._loopback(node, WrenchStamped, 2.0) is None
    src = source_lock.SingleSource(node, WrenchStamped, "cmd_wrench", LOOP_QOS, lambda m: True)
    assert not [p.topic_name for p in node.publishers if p.topic_name.startswith("/_rmfc/")]   # the check left
    src.destroy()


def test_a_layout_that_does_not_match_is_refused_in_one_line(node, monkeypatch):
    class Shifted(ctypes.Structure):      # rmw_message_info_t with 8 bytes too many in front
        _fields_ = [("pad", ctypes.c_int64), *source_lock._MessageInfo._fields_]
    why = source_lock._loopback(node, WrenchStamped, 2.0, Shifted)
    assert why is not None and "does not match" in why and "\n" not in why
    monkeypatch.setattr(source_lock, "_CHECKED", {rclpy.impl.implementation_singleton.rclpy_implementation
                                                  .rclpy_get_rmw_implementation_identifier(): why})
    with pytest.raises(source_lock.SourceLockUnavailable, match="refusing to start"):
        source_lock.SingleSource(node, WrenchStamped, "cmd_wrench", LOOP_QOS, lambda m: True)
