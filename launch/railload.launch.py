# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Launch the railload_ros suite for one machine.

Starts ingest_node, dynamics_node, wheel_load_node, permit_node and markers_node with
one parameter file, all in the machine's namespace and with its frame prefix; optionally
bag_replay (a recorded cycle as the sensor input) and robot_state_publisher (TF of the
machine from its URDF and ``joint_states``, under the same frame prefix).

    ros2 launch railload_ros railload.launch.py --show-args
    ros2 launch railload_ros railload.launch.py namespace:=excavator_7 \\
        frame_prefix:=excavator_7/ robot_state_publisher:=true
    ros2 launch railload_ros railload.launch.py \\
        bag:=$(ros2 pkg prefix railload_ros)/share/railload_ros/bags/paper_cycle

Arguments: namespace, params_file, bag, frame_prefix, parent_frame, use_sim_time, rate,
loop, robot_state_publisher, markers, logbook, cab_display, fastdds_profile, respawn.

With ``respawn:=true`` launch starts every node of the suite (and markers_node) again
:data:`RESPAWN_DELAY` s after its process ended (a crash, a SIGKILL; not bag_replay,
which ends at the end of its bag and would otherwise play it again); a frozen process
is not ended by it: the motion permit drops then (docs/permit.md), and a supervisor
that must also end a frozen node is systemd's watchdog (docs/what_happens_when.md).
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import (
    Command,
    LaunchConfiguration,
    NotEqualsSubstitution,
    PathJoinSubstitution,
    PythonExpression,
)
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import ExecutableInPackage, FindPackageShare

PACKAGE = 'railload_ros'
SUITE = ('ingest_node', 'dynamics_node', 'wheel_load_node', 'permit_node')
#: Seconds between a node's end and its respawn: a node that cannot start (a bad
#: parameter file exits 2 at once) is then tried five times a second, not in a busy loop.
RESPAWN_DELAY = 0.2


def generate_launch_description() -> LaunchDescription:
    """The suite's nodes, the markers, the optional replay and robot_state_publisher."""
    params_file = LaunchConfiguration('params_file')
    namespace = LaunchConfiguration('namespace')
    bag = LaunchConfiguration('bag')
    frame_prefix = ParameterValue(LaunchConfiguration('frame_prefix'), value_type=str)
    use_sim_time = ParameterValue(LaunchConfiguration('use_sim_time'), value_type=bool)
    common = {'frame_prefix': frame_prefix, 'use_sim_time': use_sim_time}
    respawn = {'respawn': LaunchConfiguration('respawn'), 'respawn_delay': RESPAWN_DELAY}

    arguments = [
        DeclareLaunchArgument(
            'namespace', default_value='',
            description="namespace of this machine's topics, e.g. excavator_7"),
        DeclareLaunchArgument(
            'params_file',
            default_value=PathJoinSubstitution(
                [FindPackageShare(PACKAGE), 'config', 'excavator_17t.yaml']),
            description='parameter file of the machine (ROS 2 format, /**: ros__parameters)'),
        DeclareLaunchArgument(
            'bag', default_value='',
            description='rosbag2 folder to replay as the sensor input (empty: none, the '
                        "machine's drivers publish)"),
        DeclareLaunchArgument(
            'frame_prefix', default_value='',
            description='put in front of every frame id (TF and headers), e.g. '
                        'excavator_7/ for several machines on one TF tree'),
        DeclareLaunchArgument(
            'parent_frame', default_value='',
            description='robot_state_publisher: hang <frame_prefix>track_center under this '
                        'frame (e.g. base_link, REP-105) by a fixed joint at its origin; '
                        "empty: the machine's tree stands alone"),
        DeclareLaunchArgument(
            'use_sim_time', default_value='false',
            description='take the time from /clock (ros2 bag play --clock)'),
        DeclareLaunchArgument(
            'rate', default_value='1.0', description='replay speed (1.0 = recorded speed)'),
        DeclareLaunchArgument(
            'loop', default_value='false', description='replay the bag over and over'),
        DeclareLaunchArgument(
            'robot_state_publisher', default_value='false',
            description='also start robot_state_publisher with the URDF from '
                        "'railload urdf --params <params_file>'"),
        DeclareLaunchArgument(
            'markers', default_value='true',
            description='start markers_node (visualization_msgs/MarkerArray for RViz)'),
        DeclareLaunchArgument(
            'logbook', default_value='false',
            description="start logbook_node: the machine's logbook and the live weighing "
                        '(config/logbook.yaml; docs/logbook.md)'),
        DeclareLaunchArgument(
            'cab_display', default_value='false',
            description="start cab_display_node: the cab's page over HTTP "
                        '(config/logbook.yaml; docs/logbook.md)'),
        DeclareLaunchArgument(
            'respawn', default_value='false',
            description='start every node of the suite and markers_node again when its '
                        'process ends (not bag_replay, which ends with its bag)'),
        DeclareLaunchArgument(
            'fastdds_profile', default_value='true',
            description="give the suite's processes railload's Fast DDS XML profile "
                        '(false: the rmw_fastrtps defaults; docs/parameters.md)'),
    ]

    environment = [SetEnvironmentVariable('RAILLOAD_FASTDDS_PROFILE',
                                          LaunchConfiguration('fastdds_profile'))]

    suite = [
        Node(package=PACKAGE, executable=executable, namespace=namespace,
             parameters=[params_file, common], output='screen', **respawn)
        for executable in SUITE
    ]

    markers = Node(
        package=PACKAGE, executable='markers_node', namespace=namespace,
        parameters=[params_file, common], output='screen', **respawn,
        condition=IfCondition(LaunchConfiguration('markers')))

    logbook_file = PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'logbook.yaml'])
    # Off the alarm path: they only read the suite's topics (docs/logbook.md).
    logbook = Node(
        package=PACKAGE, executable='logbook_node', namespace=namespace,
        parameters=[params_file, logbook_file, common], output='screen', **respawn,
        condition=IfCondition(LaunchConfiguration('logbook')))
    cab_display = Node(
        package=PACKAGE, executable='cab_display_node', namespace=namespace,
        parameters=[params_file, logbook_file, common], output='screen', **respawn,
        condition=IfCondition(LaunchConfiguration('cab_display')))

    replay = Node(
        package=PACKAGE, executable='bag_replay', namespace=namespace,
        parameters=[params_file, {
            'bag_path': ParameterValue(bag, value_type=str),
            'rate': ParameterValue(LaunchConfiguration('rate'), value_type=float),
            'loop': ParameterValue(LaunchConfiguration('loop'), value_type=bool),
            # The nodes start with it; a busy machine takes them seconds to be
            # discovered, and the replay starts as soon as they are.
            'wait_for_subscribers': 30.0,
            # The bag's time on /clock for nodes on sim time (ros2 bag play --clock).
            'publish_clock': ParameterValue(PythonExpression(
                ["100.0 if '", LaunchConfiguration('use_sim_time'), "' == 'true' else 0.0"]),
                value_type=float),
            'use_sim_time': use_sim_time}],
        output='screen', condition=IfCondition(NotEqualsSubstitution(bag, '')))

    # The URDF's links carry the prefix already, so robot_state_publisher gets none.
    robot_description = ParameterValue(
        Command([ExecutableInPackage('railload', PACKAGE), ' urdf --params ', params_file,
                 ' --frame-prefix=', LaunchConfiguration('frame_prefix'),
                 ' --parent-frame=', LaunchConfiguration('parent_frame')]),
        value_type=str)
    state_publisher = Node(
        package='robot_state_publisher', executable='robot_state_publisher',
        namespace=namespace,
        parameters=[{'robot_description': robot_description, 'use_sim_time': use_sim_time}],
        output='screen', condition=IfCondition(LaunchConfiguration('robot_state_publisher')))

    return LaunchDescription([*arguments, *environment, *suite, markers, logbook, cab_display,
                              replay, state_publisher])
