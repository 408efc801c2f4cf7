# railload_ros: an AS-BUILT 17 t rail-road excavator -- the machine of
# config/excavator_17t.yaml as it might come out of the works and into service, for the
# synthesizer's ground truth only:
#   railload synth --out /tmp/as_built --truth config/excavator_17t_as_built.yaml
# Whoever analyses such a bag keeps the nominal file: this is the machine the monitor
# does NOT know.  Every value that differs from the nominal file says by how much and why
# ("was" = the nominal value).  Assumed, not measured: the magnitudes are typical ones,
# with the reasons given.
#   * Masses +-10..20 %: rolled plate is delivered within +-5..8 % of its nominal
#     thickness, welds, paint, hoses and pipes, wear plates, a quick coupler or a
#     heavier rail-gear option add what the drawing does not show; a thinner-walled
#     barrel takes some off.
#   * Centres of mass moved 5..15 cm: the same attachments sit off the member's axis.
#   * Inertias +-30 %: they follow the mass and its distribution (~ m L^2), both off.
#   * Geometry (pins, lengths) as nominal: machined within millimetres.
# The truth: block at the end holds what the estimating model leaves out altogether
# (friction, the cylinders' and the linkage's own inertia, transducer errors); only the
# synthesizer reads it (railload_ros/synth/truth/effects.py), the core's loader ignores
# it.  SI units throughout.  Frames and conventions: as config/excavator_17t.yaml.
/**:
  ros__parameters:
    machine_id: "excavator_17t"  # [-] chosen: names this machine in every diagnostic status
                                #     (hardware_id); one id per machine of a fleet
    support:
      wheelbase: 4.610          # L [m], paper Table 1: distance between the two rail axles
      gauge: 1.435              # H [m], paper Table 1: standard gauge, contact-point spacing
      cant: 0.0                 # [rad] assumed: straight level track; + = left rail higher
    wheel:
      flange_angle: 1.2217      # [rad] assumed: 70 deg, usual rail-wheel flange angle (Nadal)
      friction: 0.3             # [-] assumed: dry wheel-flange friction for Nadal's limit
    undercarriage:              # L1: chassis with rail gear (paper: 7040 kg)
      mass: 7885.0              # [kg] +12 % (was 7040): heavier rail-gear option, ballast
      com: [0.08, -0.06, 0.80]  # [m] moved 8, 6, 5 cm (was [0, 0, 0.75]): tool boxes, tank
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
      motor_mass: 28.0          # [kg] +12 % (was 25): motor with brake valve block
      motor_position: [0.40, -0.70, 0.20]  # [m] [rho, lateral, h] on the platform from P_s,
                                #     assumed: beside the slewing ring, right of the boom
    platform:                   # L2: rotating upper structure with counterweight
      mass: 7445.0              # [kg] +10 % (was 6765): ballast plate in the counterweight
                                #     and a heavier cab guard for rail work
      com: [-0.68, 0.07, 0.60]  # [m] moved 8, 7, 5 cm (was [-0.60, 0, 0.55]): the ballast at
                                #     the back, cab and tank on the right
      inertia: [5000.0, 7900.0, 10800.0]  # [kg*m^2] +19..+20 % (was [4200, 6600, 9000]):
                                #     the added mass at the far end of the block
    boom:                       # L3
      length: 5.0               # s3 [m] paper Table 1: pivot O3 to stick pin O4
      mass: 1425.0              # [kg] +12 % (was 1270): reinforcements, hose and pipe runs
      pivot: [0.25, 0.65]       # O3 [m] [rho, h] from P_s, assumed: boom foot ahead of the
                                #     swing axis, 1.95 m above the rail
      com: [2.47, 0.38]         # [m] moved 12, 8 cm (was [2.35, 0.30]): pipes on the top
                                #     plate; was: near mid-length, above the pin
                                #     line (bent "banana" boom)
      inertia: [150.0, 3500.0, 3600.0]  # [kg*m^2] +25..+27 % (was [120, 2750, 2850]),
                                #     assumed: slender box 5.4 m x 0.8 m x 0.5 m
      angle_range: [-0.6109, 0.8727]  # [rad] theta3 limits, assumed: -35 deg to +50 deg
    stick:                      # L4
      length: 1.8               # s4 [m] paper Table 1: O4 to bucket pin O5
      mass: 495.0               # [kg] +15 % (was 430): thicker plate, wear strips
      com: [0.74, 0.02]         # [m] moved 9, 6 cm (was [0.65, 0.08])
      inertia: [12.0, 136.0, 144.0]  # [kg*m^2] -20 % (was [15, 170, 180])
      angle_range: [-2.6180, -0.6981]  # [rad] theta4 limits, assumed: -150 deg to -40 deg
    bucket:                     # L5 (the rocker and link of the bucket linkage are lumped in)
      length: 1.3               # s5 [m] paper Table 1: bucket pin O5 to cutting edge
      mass: 620.0               # [kg] +15 % (was 540): teeth, wear plates, quick coupler
      com: [0.63, 0.19]         # [m] moved 8, 9 cm (was [0.55, 0.28]): coupler at the pins
      inertia: [78.0, 117.0, 143.0]  # [kg*m^2] +30 % (was [60, 90, 110])
      angle_range: [-2.8798, 0.6109]  # [rad] theta5 limits, assumed: -165 deg to +35 deg
      capacity: 0.6             # [m^3] paper Table 1
      material_density: 1500.0  # [kg/m^3] paper Table 1 (gamma_z): 900 kg per full bucket
      payload_com: [1.30, 0.0]  # [m] [u, w] from O5, paper: the material at the cutting edge
                                #     (u = s5); railload calibrate fits it from the test load
                                #     held at several curl angles (docs/calibration.md)
    boom_cylinder:              # C3, two cylinders side by side acting as one
      count: 2                  # [-] paper Table 1 "2xC3"
      mass: 184.0               # [kg] each, -10 % (was 205): thinner-walled barrel
      piston_diameter: 0.115    # d31 [m] paper Table 1
      rod_diameter: 0.080       # d32 [m] paper Table 1
      base_pin: [0.70, -0.20]   # [m] [rho, h] on the platform from P_s, assumed
      rod_pin: [2.50, -0.40]    # [m] [u, w] on the boom from O3, assumed: boom underside
      min_length: 1.66          # [m] pin-to-pin fully retracted, assumed (theta3 ~ -34 deg)
      max_length: 2.88          # [m] fully extended, assumed (theta3 ~ +49 deg)
      com_fraction: 0.45        # [-] assumed: centre of mass 45 % of the way base -> rod pin
    stick_cylinder:             # C4
      count: 1                  # [-] paper Table 1 "1xC4"
      mass: 320.0               # [kg] +14 % (was 280): with its hose-burst valve
      piston_diameter: 0.140    # d41 [m] paper Table 1
      rod_diameter: 0.090       # d42 [m] paper Table 1
      base_pin: [3.20, 0.55]    # [m] [u, w] on the boom from O3, assumed: boom top
      rod_pin: [-0.55, 0.30]    # [m] [u, w] on the stick from O4, assumed: stick heel
      min_length: 1.58          # [m] assumed (theta4 ~ -41 deg)
      max_length: 2.47          # [m] assumed (theta4 ~ -149 deg)
      com_fraction: 0.45        # [-] assumed
    bucket_cylinder:            # C5, drives the bucket through a four-bar linkage
      count: 1                  # [-] paper Table 1 "1xC5"
      mass: 215.0               # [kg] +13 % (was 190): with its hose-burst valve
      piston_diameter: 0.115    # d51 [m] paper Table 1
      rod_diameter: 0.080       # d52 [m] paper Table 1
      base_pin: [-0.29, 0.49]   # [m] [u, w] on the stick from O4, assumed
      min_length: 1.38          # [m] assumed (theta5 ~ +34 deg)
      max_length: 2.28          # [m] assumed (theta5 ~ -164 deg)
      com_fraction: 0.45        # [-] assumed
    bucket_linkage:             # backhoe four-bar: rocker on the stick, link to the bucket
      rocker_pivot: [1.52, 0.06]  # E [m] [u, w] on the stick from O4, assumed
      rocker_length: 0.50       # |E K| [m] assumed; K = cylinder rod pin
      link_length: 0.60         # |K F| [m] assumed
      bucket_pin: [0.06, 0.32]  # F [m] [u, w] on the bucket from O5, assumed
      assembly: 1               # [-] +1/-1: which of the two closures of the four-bar,
                                #     assumed (+1: K on the left of E -> F)
    hydraulics:
      max_pressure: 4.0e+07     # [Pa] assumed: above 40 MPa a transducer reading is a fault
                                #     (relief valves of such machines open at 32-35 MPa)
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

    truth:                      # what the estimating model leaves out (synthesizer only)
      # Coulomb + viscous friction of each drive, F = coulomb*tanh(v/smoothing) +
      # viscous*v against the motion [N, N*s/m; swing N*m, N*m*s/rad].  Assumed: seal and
      # guide-band friction of a few per cent of the force, the order reported for
      # excavator cylinders (e.g. Tafazoli et al., IEEE Trans. Control Syst. Technol.
      # 6(4), 1998, who identified Coulomb and viscous terms of each joint).  Here about
      # 2 % Coulomb + 1 % viscous of the largest force of the paper's task (boom 161 kN,
      # stick 120 kN, bucket 141 kN at up to 0.19 m/s; swing 32 kN*m at 0.5 rad/s).
      boom_cylinder:            # both cylinders together
        coulomb: 3200.0         # [N] ~2 % of 161 kN
        viscous: 9000.0         # [N*s/m] 1.6 kN at 0.18 m/s
        smoothing: 0.005        # [m/s] the Coulomb part fades out below ~5 mm/s
        rod_fraction: 0.35      # [-] rod + piston share of the cylinder's mass, assumed
        barrel_com: 0.70        # [m] from the base pin, assumed: mid-barrel (1.5 m barrel)
        barrel_length: 1.50     # [m] assumed: retracted length less the rod eye
        rod_com: 0.60           # [m] from the rod pin, assumed
        rod_length: 1.40        # [m] assumed: stroke 1.22 m + piston and eye
      stick_cylinder:
        coulomb: 2400.0         # [N] 2 % of 120 kN
        viscous: 7000.0         # [N*s/m] 1.2 kN at 0.17 m/s
        smoothing: 0.005        # [m/s]
        rod_fraction: 0.35      # [-] assumed
        barrel_com: 0.65        # [m] assumed
        barrel_length: 1.45     # [m] assumed
        rod_com: 0.50           # [m] assumed
        rod_length: 1.10        # [m] assumed: stroke 0.89 m + piston and eye
      bucket_cylinder:
        coulomb: 2800.0         # [N] 2 % of 141 kN
        viscous: 7000.0         # [N*s/m] 1.3 kN at 0.19 m/s
        smoothing: 0.005        # [m/s]
        rod_fraction: 0.35      # [-] assumed
        barrel_com: 0.58        # [m] assumed
        barrel_length: 1.25     # [m] assumed
        rod_com: 0.48           # [m] assumed
        rod_length: 1.05        # [m] assumed: stroke 0.90 m + piston and eye
      swing:                    # slewing ring, gear and motor drag, on the platform
        coulomb: 950.0          # [N*m] 3 % of 32 kN*m, assumed: ring-bearing friction
        viscous: 1900.0         # [N*m*s/rad] 0.95 kN*m at 0.5 rad/s, assumed: gear churning
        smoothing: 0.01         # [rad/s]
      cylinder_inertia: true    # barrel and rod as bodies (their masses as above)
      linkage_inertia: true     # rocker and link as bodies, their masses out of the bucket's
      bucket_linkage:
        rocker_mass: 50.0       # [kg] assumed: two 25 mm plates 0.5 m x 0.15 m and a boss
        link_mass: 35.0         # [kg] assumed: two plates 0.6 m x 0.12 m
      # Transducer errors, reading = (1 + gain)*true + offset.  Assumed: 0..60 MPa
      # pressure transducers of accuracy class 0.5 % of full scale (offset up to 0.3 MPa,
      # gain up to 0.5 %) and stroke sensors zeroed within a few millimetres (swing encoder
      # within 0.2 deg), order swing_a, swing_b, boom_head, boom_rod, stick_head, stick_rod,
      # bucket_head, bucket_rod / swing, boom, stick, bucket cylinder.
      pressure_offset: [1.5e+05, -1.0e+05, 2.0e+05, -1.2e+05, 8.0e+04, 1.8e+05, -1.5e+05,
                        1.0e+05]  # [Pa]
      pressure_gain: [0.004, -0.003, 0.005, -0.004, 0.003, -0.005, 0.004, 0.002]  # [-]
      stroke_offset: [0.0035, 0.002, -0.0015, 0.0025]  # [rad, m, m, m]
      # Not set on this machine (each off, its default below; the truth's support and the
      # transducers' timing, railload_ros/synth/truth/contacts.py and synth/sensors.py):
      # support:
      #   wheel_stiffness: [1.0e+7, 1.0e+7, 1.0e+7, 1.0e+7]  # [N/m] A..D, assumed: a
      #                         rail-gear spring in series with wheel, rail and sleeper
      #   chassis_torsion: .inf # [N*m/rad] axle to axle; .inf = rigid chassis
      #   oscillating_axle: none  # none (both locked), front or rear (a free pivot)
      # sensors:
      #   pressure_lag: 0.0     # [s] first-order time constant of each transducer
      #   pressure_skew: 0.0    # [s] one value or 8 (line order above): each transducer
      #                         samples this much before the strokes (5-20 ms is typical)
      #   noise: 0.0            # [Pa] coloured (Gauss-Markov) noise, standard deviation
      #   noise_time: 0.1       # [s] its correlation time
      #   bus_period: 0.0       # [s] CAN frames of the pressures, held between frames
      #   bus_offset: 0.0       # [s] the first frame after t = 0
