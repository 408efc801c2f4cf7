# colcon's defaults in this workspace (colcon-defaults reads this file from the current
# folder): the top-level package railload_ros and the interface package railload_msgs
# beside it.  colcon does not look inside a package's folder for more packages, so a
# plain `colcon build` at the root would find railload_ros only.
build:
  paths: [".", "railload_msgs"]
test:
  paths: ["."]
list:
  paths: [".", "railload_msgs"]
