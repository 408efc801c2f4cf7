# Environment for running railload_ros from this repository (bash; source it, do not run it):
#
#     source .ci/env.sh          # from anywhere; finds the repository from its own path
#
# After it, `python` is the .venv interpreter and rclpy (PyPI ROS 2 Jazzy wheels) imports in
# it and in every process it starts, including the installed executables under
# install/railload_ros/lib/railload_ros/.  What it sets, and why:
#
#   PATH, VIRTUAL_ENV      .venv/bin first (the venv is made by `make venv`)
#   LD_LIBRARY_PATH        <venv>/lib and site-packages/ros_*.libs, the C libraries of the
#   _ROS_WHEELS_BOOTSTRAP_COMPLETE=1   ROS wheels.  ros-wheels-bootstrapper would otherwise
#                          re-execute every Python process once to set the same path.
#   AMENT_PREFIX_PATH      the colcon install space install/railload_ros if it exists (by
#                          sourcing install/setup.bash), then the venv prefix (the ament
#                          index of the ROS wheels)
#   PATH (install)         install/railload_ros/lib/railload_ros: the railload command
#   ROS_DOMAIN_ID          a private domain 1..101 per shell: PID-derived, and held with a
#                          lock file under /tmp so that parallel runs do not share one
#                          (kept if already set, unless RAILLOAD_FRESH_DOMAIN=1)
#   ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST   no traffic beyond this machine
#   RMW_IMPLEMENTATION=rmw_fastrtps_cpp, PYTHONUNBUFFERED=1, MPLBACKEND=Agg,
#   ROS_LOG_DIR=<repo>/log/ros (not ~/.ros)
#
# RAILLOAD_VENV overrides the venv location.  RAILLOAD_NO_INSTALL=1 skips install/setup.bash.

railload_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
railload_venv="${RAILLOAD_VENV:-$railload_root/.venv}"
export RAILLOAD_ROOT="$railload_root"

_railload_prepend() {
    # _railload_prepend VAR DIR: put DIR first in the colon-separated VAR, once.
    local name="$1" dir="$2" current
    current="${!name:-}"
    case ":$current:" in
        *":$dir:"*) current="$(printf '%s' ":$current:" | sed "s#:$dir:#:#g; s#^:##; s#:\$##")" ;;
    esac
    export "$name=$dir${current:+:$current}"
}

if [ ! -x "$railload_venv/bin/python" ]; then
    echo "railload env: no venv at $railload_venv (run: make venv)" >&2
else
    export VIRTUAL_ENV="$railload_venv"
    _railload_prepend PATH "$railload_venv/bin"
    for _railload_site in "$railload_venv"/lib/python3.*/site-packages; do
        for _railload_libs in "$_railload_site"/ros_*.libs; do
            [ -d "$_railload_libs" ] && _railload_prepend LD_LIBRARY_PATH "$_railload_libs"
        done
    done
    _railload_prepend LD_LIBRARY_PATH "$railload_venv/lib"
    export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
    # The venv is the underlay: last on AMENT_PREFIX_PATH, after any install space.
    case ":${AMENT_PREFIX_PATH:-}:" in
        *":$railload_venv:"*) ;;
        *) export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH:+$AMENT_PREFIX_PATH:}$railload_venv" ;;
    esac
fi

if [ "${RAILLOAD_NO_INSTALL:-0}" != 1 ] && [ -f "$railload_root/install/setup.bash" ]; then
    # shellcheck disable=SC1091
    source "$railload_root/install/setup.bash"
    # ament_python puts executables in lib/<package> (where `ros2 run` finds them); put
    # them on PATH too, so that `railload ...` works as the README writes it.
    _railload_prepend PATH "$railload_root/install/railload_ros/lib/railload_ros"
fi

railload_private_domain() {
    # Pick a ROS_DOMAIN_ID in 1..101, starting from one derived from this shell's PID, and
    # hold a lock on it for as long as this shell (and whatever inherits fd 9) lives.
    local start=$(( $$ % 101 )) i id
    for (( i = 0; i < 101; i++ )); do
        id=$(( (start + i) % 101 + 1 ))
        if ! command -v flock >/dev/null 2>&1; then
            break
        fi
        if { exec 9>"/tmp/railload_ros_domain_$id.lock"; } 2>/dev/null && flock -n 9; then
            break
        fi
    done
    export ROS_DOMAIN_ID="$id"
}

if [ -z "${ROS_DOMAIN_ID:-}" ] || [ "${RAILLOAD_FRESH_DOMAIN:-0}" = 1 ]; then
    railload_private_domain
fi
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$railload_root/log/ros}"
export PYTHONUNBUFFERED=1
export MPLBACKEND="${MPLBACKEND:-Agg}"
unset _railload_site _railload_libs
