# railload_ros: an AS-BUILT 17 t rail-road excavator, HARSHER -- the machine of
# config/excavator_17t_as_built.yaml (the same masses, centres, inertias and the same
# truth: effects, with the reasons given there) with every further way a real machine
# departs from the estimating model switched on, for the synthesizer's ground truth only:
#   railload synth --out /tmp/harsher --truth config/excavator_17t_as_built_harsher.yaml
#   railload accuracy --as-built config/excavator_17t_as_built_harsher.yaml
# Whoever analyses such a bag keeps the nominal file (or one calibrated on recordings of
# this machine).  Added to the as-built file, each in the truth: block and each outside
# the calibration's prior (no parameter of the fit can absorb it):
#   * the carried material a body in the bucket, its centre inside the bucket;
#   * a quick coupler of 400 kg on the bucket pins;
#   * the pins 3..5 mm off the drawing;
#   * seal friction with stiction (a breakaway force above the Coulomb level, a Stribeck
#     curve) that grows with the chamber pressures;
#   * line losses of a few bar at full flow between each chamber and its transducer;
#   * the swing drive's efficiency by the direction of the power flow;
#   * the truth's own support: four wheel springs within +-15 % of each other and a chassis
#     that twists (the front axle's oscillation locked, as when working);
#   * the pressure transducers' timing: a 15 ms lag, a skew of 5-20 ms against the
#     strokes, coloured noise, the pressures on a CAN bus in 10 ms frames.
# Assumed, not measured: the magnitudes are typical ones, with the reasons given.
# The rest of this header is the as-built file's:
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
      # Seal friction, harsher (railload_ros/synth/truth/hydraulics.py): the Coulomb level
      # above grows by pressure_area*(p_head + p_rod), the breakaway level is breakaway +
      # the same, a Stribeck curve exp(-(v/stribeck_velocity)^2) joins them, and LuGre
      # bristles of stiffness breakaway/presliding hold the rod at rest.  Assumed:
      # breakaway ~1.6x the Coulomb level (suppliers of PTFE and polyurethane lips quote
      # 1.3..2); pressure_area: what the pressure adds to the lips' contact load times a
      # friction coefficient, ~0.1 x 1 mm effective contact x the piston and rod seals'
      # circumferences (stick: 0.1 * 0.001 * pi * (0.14 + 0.09) ~ 7e-5 m^2, 1.5 kN at
      # 20 MPa of p_head + p_rod); the boom's two cylinders count twice.  Stribeck
      # velocity 10 mm/s, presliding 0.1 mm (the lips' elastic travel).
      boom_cylinder:            # both cylinders together
        coulomb: 3200.0         # [N] ~2 % of 161 kN
        viscous: 9000.0         # [N*s/m] 1.6 kN at 0.18 m/s
        smoothing: 0.005        # [m/s] the Coulomb part fades out below ~5 mm/s
        pressure_area: 1.4e-04  # [m^2] growth of the friction with p_head + p_rod
        breakaway: 5200.0        # [N] at zero pressure, above the coulomb level
        stribeck_velocity: 0.01  # [m/s]
        presliding: 1.0e-04     # [m]
        rod_fraction: 0.35      # [-] rod + piston share of the cylinder's mass, assumed
        barrel_com: 0.70        # [m] from the base pin, assumed: mid-barrel (1.5 m barrel)
        barrel_length: 1.50     # [m] assumed: retracted length less the rod eye
        rod_com: 0.60           # [m] from the rod pin, assumed
        rod_length: 1.40        # [m] assumed: stroke 1.22 m + piston and eye
      stick_cylinder:
        coulomb: 2400.0         # [N] 2 % of 120 kN
        viscous: 7000.0         # [N*s/m] 1.2 kN at 0.17 m/s
        smoothing: 0.005        # [m/s]
        pressure_area: 7.0e-05  # [m^2] growth of the friction with p_head + p_rod
        breakaway: 3900.0        # [N] at zero pressure, above the coulomb level
        stribeck_velocity: 0.01  # [m/s]
        presliding: 1.0e-04     # [m]
        rod_fraction: 0.35      # [-] assumed
        barrel_com: 0.65        # [m] assumed
        barrel_length: 1.45     # [m] assumed
        rod_com: 0.50           # [m] assumed
        rod_length: 1.10        # [m] assumed: stroke 0.89 m + piston and eye
      bucket_cylinder:
        coulomb: 2800.0         # [N] 2 % of 141 kN
        viscous: 7000.0         # [N*s/m] 1.3 kN at 0.19 m/s
        smoothing: 0.005        # [m/s]
        pressure_area: 6.0e-05  # [m^2] growth of the friction with p_head + p_rod
        breakaway: 4500.0        # [N] at zero pressure, above the coulomb level
        stribeck_velocity: 0.01  # [m/s]
        presliding: 1.0e-04     # [m]
        rod_fraction: 0.35      # [-] assumed
        barrel_com: 0.58        # [m] assumed
        barrel_length: 1.25     # [m] assumed
        rod_com: 0.48           # [m] assumed
        rod_length: 1.05        # [m] assumed: stroke 0.90 m + piston and eye
      swing:                    # slewing ring, gear and motor drag, on the platform
        coulomb: 950.0          # [N*m] 3 % of 32 kN*m, assumed: ring-bearing friction
        viscous: 1900.0         # [N*m*s/rad] 0.95 kN*m at 0.5 rad/s, assumed: gear churning
        smoothing: 0.01         # [rad/s]
        power_flow_efficiency: true  # motoring tau = dp V i eta / (2 pi), braking
                                #     tau = dp V i / (2 pi eta): the gear's and the motor's
                                #     losses are taken from the power that flows through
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
      # Carried material as a body in the bucket.  com [u, w] in the bucket frame from
      # O5 (u towards the edge, w into the bucket): assumed 0.60 m along and 0.25 m in
      # (the edge is 1.30 m out; the bucket's own centre is [0.63, 0.19]); gyration radii
      # [m] assumed: a 0.6 m^3 heap ~0.85 m across, ~0.3 m about its centre.
      load_body:
        enabled: true
        com: [0.60, 0.25]       # [m]
        gyration: [0.30, 0.30, 0.35]  # [m] about u, w, n
      # A quick coupler between stick and bucket, fixed to the bucket: 400 kg (couplers
      # of 14-20 t machines weigh 300..500 kg), its centre between O5 and the link pin F
      # ([0.06, 0.32]), inertias of a 0.6 x 0.5 x 0.4 m block.
      attachment:
        mass: 400.0             # [kg]
        com: [0.10, 0.28]       # [m] [u, w] from O5 in the bucket frame
        inertia: [14.0, 17.0, 20.0]  # [kg*m^2] principal, about u, w, n
      # Pins off the drawing by 3..5 mm ([du, dw] in the member's frame; the boom foot
      # [drho, dh] on the platform): bores machined within +-0.5 mm, but a welded
      # structure's bosses sit within a few millimetres, and pins and bushes wear.
      pin_offsets:
        boom_pivot: [0.004, -0.003]               # [m]
        boom_cylinder_base_pin: [-0.003, 0.004]   # [m]
        boom_cylinder_rod_pin: [0.005, 0.003]     # [m]
        stick_cylinder_base_pin: [-0.004, -0.003]  # [m]
        stick_cylinder_rod_pin: [0.003, 0.005]    # [m]
        bucket_cylinder_base_pin: [0.004, 0.003]  # [m]
        bucket_linkage_rocker_pivot: [-0.003, -0.004]  # [m]
        bucket_linkage_bucket_pin: [0.005, -0.003]     # [m]
      # Line loss between each chamber and its transducer (hoses, pipes, the valve block
      # in between): dp at the rated flow 300 L/min (the two pumps' full flow of such a
      # machine), 3 bar into a chamber (the valve's meter-in edge and a hose) and 4 bar
      # out of it (the meter-out edge and the load-holding valve's check), 30 % laminar.
      # The bucket's head gives ~300 L/min when it opens fast to unload: ~4 bar.
      line_loss:
        rated_flow: 5.0e-03     # [m^3/s]
        into_chamber: 3.0e+05   # [Pa]
        out_of_chamber: 4.0e+05  # [Pa]
        laminar_fraction: 0.3   # [-]
      # The truth's support (railload_ros/synth/truth/contacts.py): unequal wheel springs,
      # a chassis that twists, the axles' choice.  Assumed, with the reasons:
      # * wheel_stiffness: 1e7 N/m is a rail-gear spring in series with wheel, rail and
      #   sleeper; each corner's differs by the spring's preload setting, the wear of its
      #   wheel and the sleeper and ballast under it: within +-15 % (the issue's +-20 %).
      # * chassis_torsion: a closed box 0.8 m x 0.5 m of 15 mm plate, 4.6 m between the
      #   axles, would give G*J/L ~ 6.5e7 N*m/rad; the carrier frame is open at the axle
      #   mounts and the slewing ring, so a third of it, 2e7 N*m/rad: the order of an
      #   axle's own roll stiffness on its wheel springs, 2 k (H/2)^2 ~ 1e7 N*m/rad, so
      #   the frame's twist shares the load noticeably.
      # * oscillating_axle none: a rail-road excavator on a wheeled carrier has an
      #   oscillating front axle for the road, with two lock cylinders that lock it as
      #   soon as the machine works or the rail gear is down (an unlocked axle while
      #   digging or lifting is the fault its interlock prevents); the lock's oil column
      #   adds compliance, taken into the chassis torsion above.
      support:
        wheel_stiffness: [1.15e+7, 0.85e+7, 0.92e+7, 1.08e+7]  # [N/m] A, B, C, D
        chassis_torsion: 2.0e+7  # [N*m/rad] axle to axle
        oscillating_axle: none  # none (both locked), front or rear (a free pivot)
      # The pressure transducers' timing and noise (railload_ros/synth/sensors.py).
      # Assumed: a strain-gauge transducer itself settles in ~1 ms, but the hose's oil
      # volume and the controller's anti-aliasing filter make a first-order lag of
      # 10-20 ms: 15 ms.  The transducers are read by a CAN node of their own, not
      # triggered by the stroke sensors' clock: each sample of a pressure is 5-20 ms
      # older than the strokes it travels with (per line, order swing_a ... bucket_rod).
      # Coloured noise: drift and pump ripple beat (0.03 MPa, 0.2 s correlation time) on
      # top of the white 0.05 MPa.  The pressures come in CAN frames every 10 ms (the
      # J1939 rate of such signals), the receiver holds the last one; the bus is not
      # locked to the strokes: its first frame 4.3 ms after t = 0.
      sensors:
        pressure_lag: 0.015     # [s] first-order time constant of each transducer
        pressure_skew: [0.008, 0.012, 0.005, 0.015, 0.010, 0.018, 0.007, 0.020]  # [s]
        noise: 3.0e+04          # [Pa] coloured (Gauss-Markov) noise, standard deviation
        noise_time: 0.2         # [s] its correlation time
        bus_period: 0.01        # [s] CAN frames of the pressures, held between frames
        bus_offset: 0.0043      # [s] the first frame after t = 0
