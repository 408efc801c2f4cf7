"""Reading and writing rosbag2 recordings with rosbags, bulk decoding of sensor messages."""
