# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""markers_node: load/total -> visualization_msgs/MarkerArray ``markers`` for RViz.

Subscribed (reliable): ``load/total`` (geometry_msgs/WrenchStamped in ``track_center``).
Published at most ``publish_rate`` times a second (RViz needs no more) and only for a
new sample: ``markers`` (visualization_msgs/MarkerArray, reliable), frame
``<frame_prefix>track_center``, stamped with the sample's stamp: the support
rectangle, the centre of pressure and each wheel's load coloured by its margin to the
alarm (the geometry is :mod:`railload_ros.core.markers`).  With no sample for
``ingest.input_timeout`` the markers turn grey ("unknown").

A display, not a safety output: the alarm is ``lift_off`` of wheel_load_node.  The wheel
loads are split from ``load/total`` by the same core function as there
(``core.wheel_split.wheel_loads``), with this node's copy of the parameter file.

Parameters: the machine's (the bundled file, as every node), ``frame_prefix`` and
``publish_rate`` [Hz] (default 10).
"""

from __future__ import annotations

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, WrenchStamped
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from railload_ros.core.markers import Shape, scene
from railload_ros.core.names import TRACK_FRAME
from railload_ros.nodes.diagnostics import RateMeter
from railload_ros.nodes.messages import NAN3
from railload_ros.nodes.parameters import MachineNode, MachineParameters
from railload_ros.nodes.qos import output_qos
from railload_ros.nodes.runtime import run_node
from railload_ros.nodes.wire import wrench_from_cdr

#: visualization_msgs/Marker type of each core.markers kind.
MARKER_TYPES = {"line_strip": Marker.LINE_STRIP, "sphere": Marker.SPHERE,
                "arrow": Marker.ARROW, "text": Marker.TEXT_VIEW_FACING}


def marker_of(shape: Shape, frame_id: str, stamp) -> Marker:
    """The visualization_msgs/Marker of one core shape."""
    marker = Marker()
    marker.header.frame_id = frame_id
    marker.header.stamp = stamp
    marker.ns = shape.namespace
    marker.id = shape.ident
    marker.type = MARKER_TYPES[shape.kind]
    if not shape.visible:
        marker.action = Marker.DELETE
        return marker
    marker.action = Marker.ADD
    marker.pose.orientation.w = 1.0
    if shape.kind in ("sphere", "text"):
        marker.pose.position.x, marker.pose.position.y, marker.pose.position.z = \
            (float(value) for value in shape.points[0])
    else:
        marker.points = [Point(x=float(x), y=float(y), z=float(z))
                         for x, y, z in shape.points]
    marker.scale.x, marker.scale.y, marker.scale.z = (float(value) for value in shape.scale)
    marker.color = ColorRGBA(r=shape.color[0], g=shape.color[1], b=shape.color[2],
                             a=shape.color[3])
    marker.text = shape.text
    marker.frame_locked = True
    return marker


class MarkersNode(MachineNode):
    """The RViz markers of the load on the track; see the module docstring."""

    def __init__(self, node_name: str = "markers_node", **kwargs):
        super().__init__(node_name, **kwargs)
        self.machine = MachineParameters.of(self)
        rate = self.declare_parameter("publish_rate", 10.0, ParameterDescriptor(
            description="most marker arrays a second [Hz]", read_only=True,
            floating_point_range=[FloatingPointRange(from_value=0.1, to_value=100.0,
                                                     step=0.0)])).value
        self.frame_id = self.machine.frame_prefix + TRACK_FRAME
        self.latest: tuple | None = None   # (sec, nanosec, force, torque), not yet shown
        self.meter = RateMeter()
        self.published = 0
        self.shown_unknown = False
        self.publisher = self.create_publisher(MarkerArray, "markers", output_qos(10))
        self.create_subscription(WrenchStamped, "load/total", self._on_total, output_qos(),
                                 raw=True)
        self.create_timer(1.0 / rate, self._on_timer)
        self.get_logger().info(f"markers_node ready: load/total -> markers ({rate:g} Hz, "
                               f"frame {self.frame_id})")

    def _on_total(self, raw: bytes) -> None:
        msg = wrench_from_cdr(raw)
        if msg is not None:
            self.latest = msg
            self.meter.tick()

    def _on_timer(self) -> None:
        if self.latest is not None:
            sec, nanosec, force, torque = self.latest
            self.latest = None
            self.shown_unknown = False
            self.publish_scene(force, torque, stamp=(sec, nanosec))
        elif self.meter.age() > self.params.input_timeout and not self.shown_unknown:
            self.shown_unknown = True
            self.publish_scene(NAN3, NAN3)

    def publish_scene(self, force, torque, stamp: tuple[int, int] | None = None) -> None:
        """Publish the markers of one total load (NaN: unknown; stamp None: now)."""
        when = (Time(sec=stamp[0], nanosec=stamp[1]) if stamp is not None
                else self.get_clock().now().to_msg())
        array = MarkerArray()
        array.markers = [marker_of(shape, self.frame_id, when)
                         for shape in scene(self.params, force, torque)]
        self.publisher.publish(array)
        self.published += 1


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run railload_ros markers_node``."""
    return run_node(MarkersNode, args)


if __name__ == "__main__":
    import sys
    sys.exit(main())
