# railload_ros: the parameters of logbook_node (the machine's logbook and the live
# weighing) and cab_display_node (the page for the cab's tablet), beside the machine's
# parameter file:
#   ros2 run railload_ros logbook_node --ros-args --params-file config/excavator_17t.yaml \
#       --params-file config/logbook.yaml
# docs/logbook.md says what each record holds and how the weighing counts.
/**/logbook_node:
  ros__parameters:
    folder: ""               # [-] chosen: the logbook's folder on the machine's disk;
                             #     empty: $ROS_HOME/railload_logbook (~/.ros/...)
    max_file_mb: 64.0        # [MB] chosen: a new file above this size (a year of
                             #     records of a busy machine is a few MB, reasoned)
    max_files: 0             # [-] chosen: keep every file (0); N keeps the newest N
    max_page_count: 0        # [pages] SQLite's default limit (0); a small value makes a
                             #     "full disk" on purpose (the tests)
    lost_after: 5.0          # [s] chosen: five diagnostics periods without a status of a
                             #     node is a fault "node lost"
    weighing:
      loaded_above: 150.0    # [kg] assumed: a cycle starts above this net payload, 17 %
                             #     of the rated 900 kg, well above the live weighing's
                             #     error of 40 kg (docs/calibration.md#the-payload-live)
      empty_below: 75.0      # [kg] assumed: ... and ends below this (hysteresis, twice
                             #     the weighing's error)
/**/cab_display_node:
  ros__parameters:
    address: "0.0.0.0"       # [-] chosen: serve on every interface (the cab's tablet
                             #     is on the machine's network); 127.0.0.1: this computer
    port: 8080               # [-] chosen: TCP port of the page (0: any free port)
    stale_after: 0.25        # [s] chosen: NO DATA once lift_off (sent at least at
                             #     alarm.heartbeat_rate, 10 Hz: 2.5 periods) is older than
                             #     this; the page judges it every 50 ms, so it shows NO
                             #     DATA within 0.5 s of the suite's last word
    page_dir: ""             # [-] the page's folder; empty: share/railload_ros/web
