"""Launch the railload_ros suite for one machine.

Starts ingest_node, dynamics_node, wheel_load_node and permit_node with one parameter
file, all in the machine's namespace; optionally bag_replay (a recorded cycle as the sensor input)
and robot_state_publisher (TF of the machine from its URDF and ``joint_states``).

    ros2 launch railload_ros railload.launch.py
    ros2 launch railload_ros railload.launch.py namespace:=excavator_7
    ros2 launch railload_ros railload.launch.py \\
        bag:=$(ros2 pkg prefix railload_ros)/share/railload_ros/bags/paper_cycle
    ros2 launch railload_ros railload.launch.py robot_state_publisher:=true

Arguments: params_file, namespace, bag, rate, loop, robot_state_publisher
(``ros2 launch railload_ros railload.launch.py --show-args``).
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import (
    Command,
    LaunchConfiguration,
    NotEqualsSubstitution,
    PathJoinSubstitution,
)
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import ExecutableInPackage, FindPackageShare

PACKAGE = 'railload_ros'


def generate_launch_description() -> LaunchDescription:
    """The suite's nodes, the optional replay and the optional robot_state_publisher."""
    params_file = LaunchConfiguration('params_file')
    namespace = LaunchConfiguration('namespace')
    bag = LaunchConfiguration('bag')

    arguments = [
        DeclareLaunchArgument(
            'params_file',
            default_value=PathJoinSubstitution(
                [FindPackageShare(PACKAGE), 'config', 'excavator_17t.yaml']),
            description='parameter file of the machine (ROS 2 format, /**: ros__parameters)'),
        DeclareLaunchArgument(
            'namespace', default_value='',
            description="namespace of this machine's topics, e.g. excavator_7"),
        DeclareLaunchArgument(
            'bag', default_value='',
            description='rosbag2 folder to replay as the sensor input (empty: none, the '
                        "machine's drivers publish)"),
        DeclareLaunchArgument(
            'rate', default_value='1.0', description='replay speed (1.0 = recorded speed)'),
        DeclareLaunchArgument(
            'loop', default_value='false', description='replay the bag over and over'),
        DeclareLaunchArgument(
            'robot_state_publisher', default_value='false',
            description='also start robot_state_publisher with the URDF from '
                        "'railload urdf --params <params_file>'"),
    ]

    suite = [
        Node(package=PACKAGE, executable=executable, namespace=namespace,
             parameters=[params_file], output='screen')
        for executable in ('ingest_node', 'dynamics_node', 'wheel_load_node', 'permit_node')
    ]

    replay = Node(
        package=PACKAGE, executable='bag_replay', namespace=namespace,
        parameters=[params_file, {
            'bag_path': ParameterValue(bag, value_type=str),
            'rate': ParameterValue(LaunchConfiguration('rate'), value_type=float),
            'loop': ParameterValue(LaunchConfiguration('loop'), value_type=bool)}],
        output='screen', condition=IfCondition(NotEqualsSubstitution(bag, '')))

    robot_description = ParameterValue(
        Command([ExecutableInPackage('railload', PACKAGE), ' urdf --params ', params_file]),
        value_type=str)
    state_publisher = Node(
        package='robot_state_publisher', executable='robot_state_publisher',
        namespace=namespace, parameters=[{'robot_description': robot_description}],
        output='screen', condition=IfCondition(LaunchConfiguration('robot_state_publisher')))

    return LaunchDescription([*arguments, *suite, replay, state_publisher])
