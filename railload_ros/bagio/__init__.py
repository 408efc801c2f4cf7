"""Reading and writing rosbag2 recordings with rosbags (the bytes of the messages are
read and written by :mod:`railload_ros.cdr`)."""
