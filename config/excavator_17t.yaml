# railload_ros: the 17 t rail-road excavator of the paper (Table 1) and every value the
# paper does not give.  One file serves every node:
#   ros2 run railload_ros wheel_load_node --ros-args --params-file config/excavator_17t.yaml
# SI units throughout (m, rad, kg, kg*m^2, Pa, N, s).
#
# Frames (docs/interfaces.md): track_center has its origin O on the top-of-rail plane
# at the centre of the four wheel contacts, x along the track to the front axle, y left,
# z up.  The manipulator works in a vertical plane through the swing axis that points
# along d = (cos psi, sin psi, 0), psi = swing.zero_yaw + theta2.  Planar points are
# given as [rho, h]: rho outward along d, h up, from the swing-axis point P_s.
# A member's own points are [u, w] from its proximal joint: u along the member's pin
# line (boom: O3 -> O4, stick: O4 -> O5, bucket: O5 -> cutting edge), w at +90 deg
# from u in the manipulator plane.
# Joint zeros: theta3 = 0 with the boom pin line horizontal; theta4 = 0 with the stick
# pin line continuing the boom's; theta5 = 0 with the bucket's pin-to-edge line
# continuing the stick's.  A positive rate turns a member counter-clockwise seen with
# d to the right and z up (about n = d x z).
/**:
  ros__parameters:
    machine_id: "excavator_17t"  # [-] chosen: names this machine in every diagnostic status
                                #     (hardware_id); one id per machine of a fleet
    support:
      wheelbase: 4.610          # L [m], paper Table 1: distance between the two rail axles
      gauge: 1.435              # H [m], paper Table 1: standard gauge, contact-point spacing
      cant: 0.0                 # [rad] assumed: straight level track; + = left rail higher
      gradient: 0.0             # [-] assumed: level track (rise over run); + = front axle higher
      # How the undercarriage divides the load onto its four wheels (core/wheel_split.py):
      # wheel springs, the chassis' twist between the axles and an oscillating axle.  Only
      # the ratios of the stiffnesses matter (the calibrated file carries the ratios the
      # weighbridge's rest poses show, at this mean).  Assumed here: the least-norm split
      # of the paper (equal springs, a rigid chassis), the prior of railload calibrate.
      wheel_stiffness: [1.0e+7, 1.0e+7, 1.0e+7, 1.0e+7]  # [N/m] assumed: A, B, C, D, a
                                #     rail-gear spring in series with wheel, rail, sleeper
      chassis_compliance: 0.0   # [rad/(N*m)] assumed: rigid chassis (1 / torsional stiffness)
      oscillating_axle: none    # [-] assumed: both axles locked while working (none, front,
                                #     rear: an axle on a free pivot about x)
    imu:                        # an undercarriage IMU for cant and gradient (core/track_tilt.py)
      input: none               # [-] chosen: none (support.cant, support.gradient) or
                                #     undercarriage (sensor_msgs/Imu on the topic imu)
      mounting_rpy: [0.0, 0.0, 0.0]  # [rad] assumed: the IMU's axes are track_center's;
                                #     measure on level track (docs/interfaces.md)
      filter_time: 1.0          # [s] chosen: the chassis' rocking on its springs while the
                                #     arm works (0.5-3 Hz) is down 10-40 x; a cant change
                                #     while travelling is followed within a few seconds
      settle_time: 3.0          # [s] chosen: three filter times (5 % of a step left)
      saturation: 39.2          # [m/s^2] assumed: a +-4 g MEMS accelerometer's range
      rate_saturation: 4.36     # [rad/s] assumed: a +-250 deg/s gyro's range
      frozen_time: 0.1          # [s] chosen: ten samples of a 100 Hz IMU exactly the same
      gravity_tolerance: 0.3    # [m/s^2] chosen: 3 % of g; a bias of 0.05 m/s^2 and the
                                #     filtered rocking stay well inside, a broken axis not
      fallback: unknown         # [-] chosen (fail-safe): an invalid IMU makes the load
                                #     unknown; parameter: use support.cant/gradient, WARN
    member_imu:                 # IMUs on the members instead of stroke sensors
                                #     (core/member_angles.py, docs/interfaces.md)
      input: strokes            # [-] chosen: strokes (the topic strokes) or members
                                #     (imu/boom, imu/stick, imu/bucket_link and swing)
      mounting: [0.0, 0.0, 0.0] # [rad] assumed: each IMU's x along its member's pin line u
                                #     (boom, stick, bucket link); fitted from the rest poses
                                #     (calibration/member_imu_mounting.py)
      gyro_bias: [0.0, 0.0, 0.0]  # [rad/s] assumed: none; fitted as the mounting is
      boom_position: [2.5, 0.3] # [m] assumed: [u, w] from O3, mid-boom on its top plate
      stick_position: [0.8, 0.2]  # [m] assumed: [u, w] from O4, on the stick's side plate
      link_position: [0.25, 0.0]  # [m] assumed: [u, w] from the rocker pivot E, mid-rocker
      filter_time: 1.0          # [s] chosen by measurement (docs/accuracy.md): the gyro
                                #     carries motions faster than this; what the compensation
                                #     of the member's acceleration misses is low-passed (Q
                                #     error 1.48 % RMS at 0.5 s, 1.18 % at 1 s, 1.11 % at
                                #     2 s); a 0.3 mrad/s bias left after calibration: 0.3 mrad
      gravity_tolerance: 1.0    # [m/s^2] chosen: 10 % of g; measured, the synthesized tasks
                                #     (digging, safe, hook_lift) stay within 0.45 (low-passed
                                #     over 0.1 s), a broken axis does not
    wheel:
      flange_angle: 1.2217      # [rad] assumed: 70 deg, usual rail-wheel flange angle (Nadal)
      friction: 0.3             # [-] assumed: dry wheel-flange friction for Nadal's limit
    undercarriage:              # L1: chassis with rail gear (paper: 7040 kg)
      mass: 7040.0              # [kg] paper Table 1
      com: [0.0, 0.0, 0.75]     # [m] track_center, assumed: centred, axle-height chassis
    swing:
      axis: [0.0, 0.0, 1.30]    # [m] P_s in track_center, assumed: slewing ring at 1.3 m
                                #     above the rail, swing axis midway between axles
      zero_yaw: 1.5707963267948966  # [rad] assumed (contract default): theta2 = 0 digs to
                                #     the left, over rail A-C, the paper's digging side
      motor_displacement: 7.5e-05   # [m^3/rev] paper Table 1: 75 cm^3 swing motor
      gear_ratio: 180.0         # [-] assumed: planetary swing drive + slewing ring, typical
                                #     for 15-20 t machines (~48 kN*m at 25 MPa)
      efficiency: 0.90          # [-] assumed: hydro-mechanical efficiency of motor + gear
      braking_efficiency: 1.1111111111111112  # [-] paper: one factor eta both ways (1 / 0.90),
                                #     tau = dp V i eta / (2 pi) braking too; a real drive has
                                #     <= 1 in tau = dp V i / (2 pi eta_b) while the platform
                                #     drives the motor; fitted by railload calibrate
      motor_mass: 25.0          # [kg] paper Table 1
      motor_position: [0.40, -0.70, 0.20]  # [m] [rho, lateral, h] on the platform from P_s,
                                #     assumed: beside the slewing ring, right of the boom
      friction_coulomb: 0.0     # [N*m] chosen: none until fitted by railload calibrate
                                #     (docs/calibration.md); taken off the measured torque
      friction_viscous: 0.0     # [N*m*s/rad] chosen: none until fitted
      torque_offset: 0.0        # [N*m] chosen: none until fitted (what the swing lines'
                                #     transducer offsets show as torque at rest)
      friction_smoothing: 0.02  # [rad/s] chosen: Coulomb term tanh(rate / this), about
                                #     the swing encoder's resolution differentiated at 100 Hz
    platform:                   # L2: rotating upper structure with counterweight
      mass: 6765.0              # [kg] paper Table 1
      com: [-0.60, 0.0, 0.55]   # [m] [rho, lateral, h] from P_s, assumed: counterweight puts
                                #     the centre of mass behind the swing axis
      inertia: [4200.0, 6600.0, 9000.0]  # [kg*m^2] principal about the com, axes (d, e, z),
                                #     assumed: 3.0 m x 2.5 m x 1.6 m block
    boom:                       # L3
      length: 5.0               # s3 [m] paper Table 1: pivot O3 to stick pin O4
      mass: 1270.0              # [kg] paper Table 1
      pivot: [0.25, 0.65]       # O3 [m] [rho, h] from P_s, assumed: boom foot ahead of the
                                #     swing axis, 1.95 m above the rail
      com: [2.35, 0.30]         # [m] [u, w] from O3, assumed: near mid-length, above the pin
                                #     line (bent "banana" boom)
      inertia: [120.0, 2750.0, 2850.0]  # [kg*m^2] principal about the com, axes (u, w, n),
                                #     assumed: slender box 5.4 m x 0.8 m x 0.5 m
      angle_range: [-0.6109, 0.8727]  # [rad] theta3 limits, assumed: -35 deg to +50 deg
    stick:                      # L4
      length: 1.8               # s4 [m] paper Table 1: O4 to bucket pin O5
      mass: 430.0               # [kg] paper Table 1
      com: [0.65, 0.08]         # [m] [u, w] from O4, assumed
      inertia: [15.0, 170.0, 180.0]  # [kg*m^2] assumed: box 2.3 m x 0.5 m x 0.4 m
      angle_range: [-2.6180, -0.6981]  # [rad] theta4 limits, assumed: -150 deg to -40 deg
    bucket:                     # L5 (the rocker and link of the bucket linkage are lumped in)
      length: 1.3               # s5 [m] paper Table 1: bucket pin O5 to cutting edge
      mass: 540.0               # [kg] paper Table 1
      com: [0.55, 0.28]         # [m] [u, w] from O5, assumed: shell on the linkage side
      inertia: [60.0, 90.0, 110.0]  # [kg*m^2] assumed
      angle_range: [-2.8798, 0.6109]  # [rad] theta5 limits, assumed: -165 deg to +35 deg
      capacity: 0.6             # [m^3] paper Table 1
      material_density: 1500.0  # [kg/m^3] paper Table 1 (gamma_z): 900 kg per full bucket
      payload_com: [1.30, 0.0]  # [m] [u, w] from O5, paper: the material at the cutting edge
                                #     (u = s5); railload calibrate fits it from the test load
                                #     held at several curl angles (docs/calibration.md)
    boom_cylinder:              # C3, two cylinders side by side acting as one
      count: 2                  # [-] paper Table 1 "2xC3"
      mass: 205.0               # [kg] each, paper Table 1
      piston_diameter: 0.115    # d31 [m] paper Table 1
      rod_diameter: 0.080       # d32 [m] paper Table 1
      base_pin: [0.70, -0.20]   # [m] [rho, h] on the platform from P_s, assumed
      rod_pin: [2.50, -0.40]    # [m] [u, w] on the boom from O3, assumed: boom underside
      min_length: 1.66          # [m] pin-to-pin fully retracted, assumed (theta3 ~ -34 deg)
      max_length: 2.88          # [m] fully extended, assumed (theta3 ~ +49 deg)
      com_fraction: 0.45        # [-] assumed: centre of mass 45 % of the way base -> rod pin
      friction_coulomb: 0.0     # [N] chosen: none until fitted by railload calibrate
                                #     (seals of all cylinders of the drive together)
      friction_viscous: 0.0     # [N*s/m] chosen: none until fitted
      force_offset: 0.0         # [N] chosen: none until fitted (the force the transducer
                                #     offsets show at no force)
    stick_cylinder:             # C4
      count: 1                  # [-] paper Table 1 "1xC4"
      mass: 280.0               # [kg] paper Table 1
      piston_diameter: 0.140    # d41 [m] paper Table 1
      rod_diameter: 0.090       # d42 [m] paper Table 1
      base_pin: [3.20, 0.55]    # [m] [u, w] on the boom from O3, assumed: boom top
      rod_pin: [-0.55, 0.30]    # [m] [u, w] on the stick from O4, assumed: stick heel
      min_length: 1.58          # [m] assumed (theta4 ~ -41 deg)
      max_length: 2.47          # [m] assumed (theta4 ~ -149 deg)
      com_fraction: 0.45        # [-] assumed
      friction_coulomb: 0.0     # [N] chosen: none until fitted by railload calibrate
                                #     (seals of all cylinders of the drive together)
      friction_viscous: 0.0     # [N*s/m] chosen: none until fitted
      force_offset: 0.0         # [N] chosen: none until fitted (the force the transducer
                                #     offsets show at no force)
    bucket_cylinder:            # C5, drives the bucket through a four-bar linkage
      count: 1                  # [-] paper Table 1 "1xC5"
      mass: 190.0               # [kg] paper Table 1
      piston_diameter: 0.115    # d51 [m] paper Table 1
      rod_diameter: 0.080       # d52 [m] paper Table 1
      base_pin: [-0.29, 0.49]   # [m] [u, w] on the stick from O4, assumed
      min_length: 1.38          # [m] assumed (theta5 ~ +34 deg)
      max_length: 2.28          # [m] assumed (theta5 ~ -164 deg)
      com_fraction: 0.45        # [-] assumed
      friction_coulomb: 0.0     # [N] chosen: none until fitted by railload calibrate
                                #     (seals of all cylinders of the drive together)
      friction_viscous: 0.0     # [N*s/m] chosen: none until fitted
      force_offset: 0.0         # [N] chosen: none until fitted (the force the transducer
                                #     offsets show at no force)
    bucket_linkage:             # backhoe four-bar: rocker on the stick, link to the bucket
      rocker_pivot: [1.52, 0.06]  # E [m] [u, w] on the stick from O4, assumed
      rocker_length: 0.50       # |E K| [m] assumed; K = cylinder rod pin
      link_length: 0.60         # |K F| [m] assumed
      bucket_pin: [0.06, 0.32]  # F [m] [u, w] on the bucket from O5, assumed
      assembly: 1               # [-] +1/-1: which of the two closures of the four-bar,
                                #     assumed (+1: K on the left of E -> F)
    hydraulics:
      friction_smoothing: 0.005 # [m/s] chosen: a cylinder's Coulomb friction is
                                #     F_c tanh(stroke speed / this) (5 mm/s: seals stick below)
      max_pressure: 4.0e+07     # [Pa] assumed: above 40 MPa a transducer reading is a fault
                                #     (relief valves of such machines open at 32-35 MPa)
    payload:
      clearance: 0.5            # [m] chosen: the cutting edge this far above the top of rail
                                #     is out of the soil; the live payload is weighed there
      window: 1.0               # [s] chosen: the live payload is the mean of the last second
                                #     out of the soil (held while digging)
    rates:
      causal_window: 0.12       # [s] chosen by measurement (docs/model.md, "Rates"): live
                                #     (causal) quadratic fit, 12 samples at 100 Hz; the
                                #     acceleration lags by (n - 1)/2 samples (55 ms), its
                                #     noise gain is 545 /s^2 (1140 at the 0.09 s of before);
                                #     longer, the swinging bucket's live payload errs more
      offline_window: 0.21      # [s] chosen by measurement (docs/model.md, "Rates"):
                                #     Savitzky-Golay window of the offline analysis, centred
      max_gap: 0.05             # [s] chosen: a larger gap between stamps restarts the rate
                                #     filter (5 periods at 100 Hz)
    alarm:
      min_wheel_load: 2000.0    # [N] assumed: ~5 % of a quarter of the machine's weight;
                                #     at or below it a wheel counts as lifting off
      hysteresis: 2000.0        # [N] assumed: the load must rise this much above the limit
      clear_delay: 0.5          # [s] assumed: ... and stay there this long to clear
      warn_fraction: 0.25       # [-] assumed: WARN below this fraction of the nominal
                                #     wheel load (a quarter of the machine's weight)
      split: "rigid"            # "rigid" (three-point after lift-off) or "paper" (eq. 13-14
                                #     clipped): which wheel-load model feeds the alarm
      heartbeat_rate: 10.0      # [Hz] chosen: lift_off and motion_permit go out with every
                                #     sample and at least this often; QoS deadline 2 periods
      liveliness_lease: 0.3     # [s] chosen: QoS liveliness lease (<= 0.5 s, the time a
                                #     relay may keep a dead suite's last "safe")
      trend_window: 0.5         # [s] chosen: least-squares window of the lift-off margin's
                                #     trend (longer: steadier, later forecast)
      forecast_horizon: 1.0     # [s] chosen: a lift-off predicted within this raises the
                                #     forecast WARN (the crew's reaction time and more)
    diagnostics:
      period: 1.0               # [s] chosen: /diagnostics of every node (diagnostic_updater's
                                #     default period)
    ingest:
      max_pressure_age: 0.05    # [s] chosen: a strokes sample joins pressures stamped no
                                #     further from it than this
      pressure_delay: 0.0       # [s] assumed: no lag of the pressures against the strokes
                                #     until railload calibrate identifies it (a strokes
                                #     sample joins the readings stamped nearest its stamp
                                #     plus this; docs/calibration.md)
      input_timeout: 0.2        # [s] chosen: watchdog, no input for this long = unknown
                                #     (20 periods at 100 Hz)
