# diagnostic_aggregator analyzers for railload_ros: /diagnostics -> /diagnostics_agg.
#
#   ros2 run diagnostic_aggregator aggregator_node --ros-args --params-file \
#       $(ros2 pkg prefix railload_ros)/share/railload_ros/config/diagnostic_aggregator.yaml
#
# The suite names its statuses "railload: <what>" in the root namespace and
# "railload /<namespace>: <what>" under one (nodes.diagnostics.status_prefix), <what> being
# "wheel A" ... "wheel D" (wheel_load_node) or the node's name (ingest_node, dynamics_node,
# wheel_load_node, permit_node, bag_replay).
#
# Railload: the machine in the root namespace.  Its expected names make a node that is
# not running show as STALE instead of missing silently.
# Railload machines: every machine in a namespace (several share /diagnostics), its
# statuses by their full names ("railload /excavator_7: wheel A").  No names can be
# expected for namespaces not known here: for a fleet of named machines, copy the group
# "railload" once per machine, change its path and put "railload /excavator_7: ..." in
# its regex and expected lists.
analyzers:
  ros__parameters:
    path: Aggregation
    railload:
      type: diagnostic_aggregator/AnalyzerGroup
      path: Railload
      analyzers:
        wheels:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Wheels
          # the four wheel statuses of wheel_load_node: Q, Y, Y/Q, dQ/Q, margin
          regex: ['^railload: wheel [A-D]$']
          expected: ['railload: wheel A', 'railload: wheel B', 'railload: wheel C',
                     'railload: wheel D']
          # published at 1 Hz: three missed in a row is stale
          timeout: 3.0
        nodes:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Nodes
          # the suite's nodes, bag_replay and any later node
          regex: ['^railload: [a-z_]+$']
          expected: ['railload: ingest_node', 'railload: dynamics_node',
                     'railload: wheel_load_node', 'railload: permit_node']
          timeout: 3.0
    railload_machines:
      type: diagnostic_aggregator/AnalyzerGroup
      path: Railload machines
      analyzers:
        wheels:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Wheels
          regex: ['^railload /[^:]+: wheel [A-D]$']
          timeout: 3.0
        nodes:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Nodes
          regex: ['^railload /[^:]+: [a-z_]+$']
          timeout: 3.0
