cmake_minimum_required(VERSION 3.8)
project(railload_msgs NONE)

# The generated C/C++ type supports need a compiler; enabled here so that the project line
# states no language the message files themselves do not need.
enable_language(C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AlarmState.msg"
  "msg/WheelLoads.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

# The PyPI wheels of the ROS 2 Jazzy message packages (the development environment's
# .venv) export the include paths of the machine that built them (/opt/python/...) on
# their *__rosidl_generator_py targets, and CMake refuses a target with an include path
# that does not exist.  Such a path is replaced by this interpreter's (Python3, NumPy:
# found by rosidl_generator_py above).  On a Jazzy install from apt every path exists and
# nothing changes.
if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.21)
  get_property(_railload_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(_target IN LISTS _railload_imported)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_fixed "")
    set(_changed FALSE)
    foreach(_dir IN LISTS _dirs)
      if(NOT _dir MATCHES "^\\$<" AND NOT EXISTS "${_dir}")
        set(_changed TRUE)
        if(_dir MATCHES "numpy")
          list(APPEND _fixed ${Python3_NumPy_INCLUDE_DIRS})
        elseif(_dir MATCHES "include/python3")
          list(APPEND _fixed ${Python3_INCLUDE_DIRS})
        endif()
      else()
        list(APPEND _fixed "${_dir}")
      endif()
    endforeach()
    if(_changed)
      list(REMOVE_DUPLICATES _fixed)
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
    endif()
  endforeach()
endif()
