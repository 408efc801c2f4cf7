# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The manipulation tasks: key poses, swing timing, soil resistance and payload.

A task (paper section 3-4) is one cycle of ``period`` seconds, repeated back to back:

* digging in the plane theta2 = dig plane (the cutting edge follows :class:`ArmKey`
  targets down into the cut and back, while the soil pushes on the bucket,
  :class:`SoilKey`);
* an abrupt lift of the loaded bucket out of the channel (a short quintic ramp of the
  boom and stick rates, keys with given rates);
* a swing with abrupt start and stop to the unloading plane while the arm rises to
  the unloading height, the material (``bucket.capacity * bucket.material_density``)
  carried from the end of digging to unloading;
* unloading (opening the bucket; the material leaves over ``dump``);
* the return swing to the next digging plane and lowering the bucket into the soil.

Times are seconds from the start of the cycle, angles of key poses in degrees (the
only non-SI values, for legibility; converted on use).  The soil resistance is given
in the rotating plane basis: ``along`` = outward along d (the soil resisting the
bucket being pulled towards the machine pushes it outwards, > 0), ``up`` = +z,
``across`` = e = z x d.

``paper`` nearly tips the machine about the right rail at ``tip_time``: the upward
soil force of that key is calibrated so that the lightest wheel it unloads (Q_a or Q_c,
by the truth's own wheel contacts) is ``tip_fraction`` of a quarter of the machine's
weight.  ``safe`` does the same kind of work gently.  The tasks beyond the two:

* ``right_rail``: the paper's task mirrored, digging over the right rail (rail B-D),
  nearly tipping the machine about the left rail;
* ``wagon_ahead``, ``wagon_behind``: digging beside the track, a full bucket swung a
  quarter turn over a wagon on the track ahead of / behind the machine and emptied
  there from a reach of about 4 m over the front / rear axle: the load moves along the
  track, onto one axle and off the other (longitudinal tipping);
* ``hook_lift``: a 1.2 t rail bundle on a 1.2 m rope from a lifting eye at the
  cutting edge (:class:`Hook`): picked up behind the machine, lifted, swung 60 deg,
  lowered and set down; its swing as a pendulum follows from the eye's motion
  (:mod:`.pendulum`), and the rope's force acts on the bucket at the edge.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace


@dataclass(frozen=True)
class ArmKey:
    """A key pose of the arm at time ``t`` [s]: joint angles theta3, theta4, theta5 [deg]
    (``delta`` True: added to the previous key's), and optionally the joint rates at the
    key [deg/s] (None entries: those of the cubic spline through the neighbouring keys;
    see :meth:`.trajectory.Profile.from_knots`)."""

    t: float
    boom: float
    stick: float
    bucket: float
    delta: bool = False
    rates: tuple[float | None, float | None, float | None] | None = None


@dataclass(frozen=True)
class SoilKey:
    """Soil resistance on the bucket at a time [s]: components [N] in (d, e, z)."""

    t: float
    along: float
    up: float
    across: float = 0.0


@dataclass(frozen=True)
class Swing:
    """A swing from rest to rest: start, stop [s]; acceleration and braking ramps [s];
    optionally the swing rate reached by the first ramp and left by the last [deg/s]
    (None: a trapezoid with one cruise rate)."""

    start: float
    stop: float
    accel_time: float
    decel_time: float
    start_rate: float | None = None
    stop_rate: float | None = None


@dataclass(frozen=True)
class Hook:
    """A load hanging from a lifting eye at the cutting edge: mass [kg], rope length [m],
    the pick-up and the set-down (start, end) [s] over which the rope takes the load
    from the ground and gives it back (linear ramps of the rope's share; the bundle
    hangs still under the eye while it is picked up), and the air drag of its swing
    [1/s] (relative velocity times this, per unit mass)."""

    mass: float
    rope: float
    pick: tuple[float, float]
    release: tuple[float, float]
    drag: float = 0.05


@dataclass(frozen=True)
class TaskSpec:
    """One manipulation task (module docstring)."""

    name: str
    description: str
    period: float
    dig_planes: tuple[float, ...]          # [deg], cycle k digs in dig_planes[k % n]
    unload_plane: float                    # [deg]
    arm: tuple[ArmKey, ...]
    swing_out: Swing
    swing_back: Swing
    soil: tuple[SoilKey, ...]
    fill: tuple[float, float]              # material enters the bucket [s]
    dump: tuple[float, float]              # material leaves the bucket [s]
    fill_fraction: float = 1.0             # of the bucket's capacity
    tip_time: float | None = None          # [s] calibrated near-tipping instant
    tip_fraction: float = 0.025            # of the nominal wheel load
    notes: dict = field(default_factory=dict)
    hook: Hook | None = None               # a load on a rope from the cutting edge


#: The paper's manipulation task (section 3-4): dig to 1.5 m below the rail, nearly tip
#: about the right rail at 2.5 s, lift abruptly at 6 s, swing to 33 deg with an abrupt
#: stop at 14.5 s, unload from about 4 m, return to a digging plane 7 deg further on.
PAPER = TaskSpec(
    name="paper",
    description="the paper's manipulation task: hard digging 1.5 m below the rail that "
                "nearly tips the machine, abrupt lift and swing stop",
    period=25.0,
    dig_planes=(0.0, -7.0),
    unload_plane=33.0,
    arm=(
        ArmKey(0.0, 5.0, -72.0, 8.0),
        ArmKey(1.2, 1.0, -73.0, 0.0),
        ArmKey(2.5, -4.0, -76.0, -20.0),
        ArmKey(3.6, -6.0, -80.0, -32.0),
        ArmKey(4.6, -8.0, -88.0, -58.0),
        ArmKey(5.8, -9.0, -97.0, -100.0, rates=(0.0, 0.0, 0.0)),
        # the abrupt lift: boom up and stick out in half a second
        ArmKey(6.3, 2.0, 3.0, 0.0, delta=True, rates=(8.0, 12.0, 0.0)),
        ArmKey(6.9, 4.8, 3.6, 0.0, delta=True, rates=(None, 0.0, None)),
        ArmKey(9.5, 20.0, -90.4, -115.0),
        ArmKey(12.0, 32.0, -75.0, -140.0),
        # reaching out over the unloading point, stopped with the swing
        ArmKey(14.1, 37.2, -56.6, -140.0, rates=(-3.5, 11.0, 0.0)),
        ArmKey(14.5, -0.7, 2.2, 0.0, delta=True, rates=(0.0, 0.0, 0.0)),
        ArmKey(14.9, 0.0, 0.0, 0.0, delta=True, rates=(0.0, 0.0, 0.0)),
        # unloading: the bucket opens
        ArmKey(16.4, 36.0, -56.0, -45.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(18.0, 36.0, -56.0, -45.0, rates=(0.0, 0.0, 0.0)),
        # return to the next digging plane, bucket down into the soil
        ArmKey(21.0, 26.0, -90.0, -60.0),
        ArmKey(23.0, 18.0, -96.0, -55.0),
        ArmKey(25.0, 5.0, -72.0, 8.0),
    ),
    swing_out=Swing(6.7, 14.5, 0.35, 0.35, start_rate=7.0, stop_rate=4.9),
    swing_back=Swing(18.0, 23.0, 1.2, 1.2),
    soil=(
        SoilKey(0.0, 3.0e3, -1.0e3),
        SoilKey(0.8, 9.0e3, -4.0e3, 300.0),
        SoilKey(1.6, 17.0e3, 6.0e3, -300.0),
        SoilKey(2.5, 24.0e3, 25.0e3, 400.0),    # up: replaced by the calibrated value
        SoilKey(3.4, 22.0e3, 16.0e3, -200.0),
        SoilKey(4.3, 14.0e3, 7.0e3, 200.0),
        SoilKey(5.2, 6.0e3, 4.0e3),
        SoilKey(5.8, 3.0e3, 3.0e3),             # the curled bucket leaving the cut
        SoilKey(6.3, 0.0, 0.0),
        SoilKey(24.4, 0.0, 0.0),
        SoilKey(25.0, 3.0e3, -1.0e3),
    ),
    fill=(4.0, 5.8),
    dump=(14.9, 16.4),
    tip_time=2.5,
    tip_fraction=0.025,
)

#: The same kind of work done gently: a shallow cut with a moderate soil force, smaller
#: bites, no abrupt motion, a slow swing with long ramps.
SAFE = TaskSpec(
    name="safe",
    description="the same kind of work done gently: a shallow cut with a moderate soil "
                "force, smaller bites (35 % of a bucket), a slow swing with long ramps; "
                "no wheel comes near lift-off",
    period=25.0,
    dig_planes=(0.0, -7.0),
    unload_plane=30.0,
    arm=(
        ArmKey(0.0, 12.0, -86.0, 0.0),
        ArmKey(1.5, 6.0, -84.0, -15.0),
        ArmKey(3.0, 2.0, -86.0, -35.0),
        ArmKey(4.5, 0.5, -92.0, -65.0),
        ArmKey(5.8, 0.0, -97.0, -95.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(8.2, 9.0, -104.0, -118.0),
        ArmKey(10.0, 20.0, -100.0, -125.0),
        ArmKey(14.5, 32.0, -80.0, -140.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(15.0, 32.0, -80.0, -140.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(16.8, 33.0, -80.0, -40.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(18.0, 33.0, -80.0, -40.0, rates=(0.0, 0.0, 0.0)),
        ArmKey(21.0, 24.0, -88.0, -50.0),
        ArmKey(23.0, 16.0, -90.0, -40.0),
        ArmKey(25.0, 12.0, -86.0, 0.0),
    ),
    swing_out=Swing(7.0, 14.5, 1.8, 1.8),
    swing_back=Swing(18.0, 23.0, 1.8, 1.8),
    soil=(
        SoilKey(0.0, 2.0e3, -0.3e3),
        SoilKey(1.0, 4.5e3, -0.8e3, 100.0),
        SoilKey(2.0, 7.0e3, 2.5e3, -100.0),
        SoilKey(3.0, 9.0e3, 5.0e3, 150.0),
        SoilKey(4.2, 7.0e3, 3.5e3, -100.0),
        SoilKey(5.2, 4.0e3, 2.0e3),
        SoilKey(5.8, 2.0e3, 1.0e3),
        SoilKey(6.5, 0.0, 0.0),
        SoilKey(24.4, 0.0, 0.0),
        SoilKey(25.0, 2.0e3, -0.3e3),
    ),
    fill=(4.0, 5.8),
    dump=(15.0, 16.8),
    fill_fraction=0.35,
)


def calibration_task(name: str, fill_fraction: float) -> TaskSpec:
    """The calibration routine of docs/calibration.md in free air (no soil), with a
    known load of ``fill_fraction`` of a full bucket held the whole time (it is in the
    bucket before the recording starts and leaves after it ends)."""
    rest = (0.0, 0.0, 0.0)
    home = (22.0, -95.0, -70.0)
    keys = [  # (t, boom, stick, bucket): rest-to-rest moves; the holds are rest poses
        (0.0, *home), (2.0, *home),
        (6.0, 46.0, -95.0, -70.0), (10.0, 8.0, -95.0, -70.0),        # boom, slow
        (11.5, 40.0, -95.0, -70.0), (13.0, 22.0, -95.0, -70.0),      # boom, fast
        (16.0, 22.0, -50.0, -70.0), (19.0, 22.0, -135.0, -70.0),     # stick, slow
        (20.2, *home),                                                # stick, fast
        (23.0, 22.0, -95.0, 20.0), (26.0, 22.0, -95.0, -150.0),      # bucket, slow
        (27.0, *home), (28.0, *home),                                 # bucket, fast
        (30.5, 30.0, -55.0, -30.0), (36.0, 30.0, -55.0, -30.0),      # swing out, stretched
        (37.5, 42.0, -135.0, -150.0), (43.0, 42.0, -135.0, -150.0),  # swing back, tucked
        (45.0, *home), (48.0, *home),
    ]
    return TaskSpec(
        name=name,
        description=f"calibration routine in free air with {100 * fill_fraction:.0f} % of a "
                    "full bucket as a known load: boom, stick and bucket sweeps at two "
                    "speeds, a swing each way, rest poses at two swing angles",
        period=48.0, dig_planes=(-30.0,), unload_plane=60.0,
        arm=tuple(ArmKey(t, *pose, rates=rest) for t, *pose in keys),
        swing_out=Swing(28.5, 34.0, 1.5, 1.5), swing_back=Swing(37.5, 42.5, 1.2, 1.2),
        soil=(SoilKey(0.0, 0.0, 0.0), SoilKey(48.0, 0.0, 0.0)),
        fill=(-0.2, -0.1), dump=(48.1, 48.2), fill_fraction=fill_fraction,
        notes={"rest_poses": ((0.0, 2.0), (34.0, 36.0), (42.5, 43.0), (45.0, 48.0))})


#: The paper's task over the right rail: every swing angle mirrored about the track's
#: axis (theta2 -> 180 deg - theta2), the same arm, soil and near-tip (now of B or D).
RIGHT_RAIL = replace(
    PAPER, name="right_rail",
    description="the paper's task mirrored over the right rail (B-D): hard digging that "
                "nearly tips the machine about the left rail, abrupt lift and swing stop",
    dig_planes=(180.0, 187.0), unload_plane=147.0,
    swing_out=Swing(6.7, 14.5, 0.35, 0.35, start_rate=-7.0, stop_rate=-4.9))


def wagon_task(name: str, unload_plane: float, where: str) -> TaskSpec:
    """Digging beside the track (the gentle cut of ``safe``) with a full bucket, swung a
    quarter turn to ``unload_plane`` [deg] and emptied over a wagon ``where``."""
    return replace(
        SAFE, name=name,
        description=f"loading a wagon {where} the machine: a full bucket from a cut "
                    f"beside the track swung a quarter turn and emptied over the wagon, "
                    f"reaching out over the {'front' if unload_plane < 0 else 'rear'} "
                    "axle (the load along the track, longitudinal tipping)",
        dig_planes=(0.0, -5.0), unload_plane=unload_plane, fill_fraction=1.0,
        arm=SAFE.arm[:7] + (
            ArmKey(14.5, 30.0, -62.0, -140.0, rates=(0.0, 0.0, 0.0)),
            ArmKey(15.0, 30.0, -62.0, -140.0, rates=(0.0, 0.0, 0.0)),
            ArmKey(16.8, 31.0, -62.0, -40.0, rates=(0.0, 0.0, 0.0)),
            ArmKey(18.0, 31.0, -62.0, -40.0, rates=(0.0, 0.0, 0.0)),
        ) + SAFE.arm[11:])


WAGON_AHEAD = wagon_task("wagon_ahead", -90.0, "ahead of")
WAGON_BEHIND = wagon_task("wagon_behind", 90.0, "behind")

#: A 1.2 t bundle of rails (two 60 kg/m rails of 10 m) lifted on a hook (class Hook):
#: picked up behind the machine, to the right of the track (theta2 = 120 deg), lifted,
#: swung 60 deg across the rear to the left with 1.5 s ramps (the bundle swings),
#: lowered, set down, and the empty arm swung back.  The reach stays at 4-4.4 m: this
#: much load out over the side at the paper's 5 m would tip the machine.
_HOOK_HOME = (22.0, -105.0, -70.0)
_HOOK_UP = (36.0, -95.0, -70.0)
HOOK_LIFT = TaskSpec(
    name="hook_lift",
    description="lifting a 1.2 t rail bundle on a 1.2 m rope from a lifting eye at the "
                "cutting edge: pick-up behind the machine, lift, a 60 deg swing across "
                "the rear that sets it swinging, lowering, set-down, the empty arm back",
    period=30.0, dig_planes=(120.0,), unload_plane=60.0,
    arm=tuple(ArmKey(t, *pose, rates=(0.0, 0.0, 0.0)) for t, pose in (
        (0.0, _HOOK_HOME), (3.0, _HOOK_HOME), (6.0, _HOOK_UP), (15.0, _HOOK_UP),
        (18.0, _HOOK_HOME), (21.0, _HOOK_HOME), (27.0, _HOOK_UP), (30.0, _HOOK_HOME))),
    swing_out=Swing(7.0, 14.0, 1.5, 1.5), swing_back=Swing(21.5, 28.0, 1.5, 1.5),
    soil=(SoilKey(0.0, 0.0, 0.0), SoilKey(30.0, 0.0, 0.0)),
    fill=(-0.2, -0.1), dump=(30.1, 30.2), fill_fraction=0.0,
    hook=Hook(mass=1200.0, rope=1.2, pick=(0.5, 2.5), release=(18.5, 20.5)))

#: The calibration routine, empty and with known loads.
CALIBRATION_TASKS = (calibration_task("calibration_empty", 0.0),
                     calibration_task("calibration_half", 0.5),
                     calibration_task("calibration_full", 1.0))

#: Every task by name (the ``--scenario`` choices).
SCENARIOS: dict[str, TaskSpec] = {spec.name: spec for spec in (
    PAPER, SAFE, RIGHT_RAIL, WAGON_AHEAD, WAGON_BEHIND, HOOK_LIFT, *CALIBRATION_TASKS)}
