<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>railload_ros</name>
  <version>0.1.0</version>
  <description>
    Wheel-rail loads of a rail-mounted excavator, computed live from its cylinder
    strokes and hydraulic pressures: joint states, the total and static load on the
    track, the digging resistance, the four wheel loads and a fail-safe lift-off alarm.
  </description>
  <maintainer email="railload@example.com">railload_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS: the nodes (rclpy >= 7.1.4 for its EventsExecutor) and the messages they use -->
  <exec_depend version_gte="7.1.4">rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- alarm/state and wheel/loads: the interface package beside this one -->
  <exec_depend>railload_msgs</exec_depend>
  <!-- logbook_node's weighing services (weighing/tare, weighing/reset_shift) -->
  <exec_depend>std_srvs</exec_depend>
  <!-- launch/railload.launch.py and what it starts; diagnostic_aggregator reads
       config/diagnostic_aggregator.yaml, rviz2 rviz/railload.rviz (both optional) -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <!-- Python libraries: Debian packages, enough for the three compute nodes; the
       minimums are Ubuntu 24.04's, which `make test-min` tests (requirements-min.txt) -->
  <exec_depend version_gte="1.26.4">python3-numpy</exec_depend>
  <exec_depend version_gte="6.0.1">python3-yaml</exec_depend>
  <exec_depend version_gte="1.11.4">python3-scipy</exec_depend>
  <!-- the offline tools: railload plot (matplotlib); bag_replay, railload analyze/synth/
       record (rosbags, a pip rule: see docs/install.md for Ubuntu 24.04) -->
  <exec_depend version_gte="3.6.3">python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend version_gte="4.66.2">python3-tqdm</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <!-- the cab page's test: headless Chromium over the DevTools protocol -->
  <test_depend>chromium</test_depend>
  <test_depend>python3-websocket</test_depend>
  <!-- the independent simulator (railload synth, the truth tests); not needed by the nodes -->
  <test_depend>pinocchio</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
