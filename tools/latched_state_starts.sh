#!/bin/bash
# Start the three nodes and `railload record` N times (default 40) from the install
# space and print, per start, whether the recorder said it was ready (lift_off's latched
# state in) within 20 s, how long it took, and how often it had to subscribe again
# (RecorderNode._await_latched_states).  The figures in railload_ros/nodes/record.py
# and docs/what_happens_when.md come from runs of this.  Needs `make build` first.
#
#   tools/latched_state_starts.sh [N]
#   RECORDER_ENV="FASTRTPS_DEFAULT_PROFILES_FILE=/path/profile.xml RMW_FASTRTPS_USE_QOS_FROM_XML=1" \
#       tools/latched_state_starts.sh 40     # the recorder under another Fast DDS profile

cd "$(dirname "$0")/.." || exit 2
source .ci/env.sh >/dev/null
bin=install/railload_ros/lib/railload_ros
work=$(mktemp -d /tmp/railload_latched.XXXXXX)
ready=0 again=0
for i in $(seq 1 "${1:-40}"); do
  rm -rf "$work/out"; pids=()
  for node in ingest_node dynamics_node wheel_load_node; do
    setsid "$bin/$node" > "$work/$node.log" 2>&1 & pids+=($!)
  done
  # shellcheck disable=SC2086  # RECORDER_ENV is a list of NAME=value words
  env ${RECORDER_ENV:-RAILLOAD_LATCHED_STARTS=1} setsid "$bin/railload" record "$work/out" \
    > "$work/record.log" 2>&1 & pids+=($!)
  start=$(date +%s.%N) state=MISS
  for _ in $(seq 1 200); do
    grep -q "the latched state is in" "$work/record.log" && { state=READY; break; }
    sleep 0.1
  done
  resubscribed=$(grep -c "subscribing again" "$work/record.log")
  [ "$state" = READY ] && ready=$((ready + 1))
  [ "$resubscribed" -gt 0 ] && again=$((again + 1))
  printf '%s %.2f s, subscribed again %s\n' "$state" "$(echo "$(date +%s.%N) - $start" | bc)" \
    "$resubscribed"
  # One after another, as the tests stop them.
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null; wait "$pid"; done
done
echo "ready: $ready of ${1:-40}; subscribed again: $again"
rm -rf "$work"
