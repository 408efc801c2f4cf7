# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The generated URDF against the parameter file and the core's kinematics and dynamics.

The forward kinematics here composes the URDF's own joint transforms (origin xyz/rpy,
then the rotation about the joint axis) with numpy, knowing nothing of the core's
complex-number chain; the core is then asked where the cutting edge is and what load
the moving machine puts on the track, and the two must agree.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from railload_ros.core.dynamics import Dynamics
from railload_ros.core.kinematics import Geometry
from railload_ros.core.names import JOINT_NAMES, TRACK_FRAME, WHEELS, wheel_frame
from railload_ros.core.params import ParameterError
from railload_ros.core.params import load_params, params_from_flat
from railload_ros.core.math_namespace import SCALAR
from railload_ros.urdf import urdf_from_params

REPO_ROOT = Path(__file__).resolve().parent.parent
PARAMS = load_params()
GEOMETRY = Geometry(PARAMS)
ROOT = ET.fromstring(urdf_from_params(PARAMS))

#: Contract table of docs/interfaces.md: wheel -> (sign of x in L/2, sign of y in H/2).
WHEEL_SIGNS = {"a": (-1, +1), "b": (-1, -1), "c": (+1, +1), "d": (+1, -1)}
#: Links that are frames only (no mass).
FRAMES = {TRACK_FRAME, "cutting_edge", *(wheel_frame(w) for w in WHEELS)}


# ----------------------------------------------------------------------------- parsing
def _floats(text: str | None, default=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([float(v) for v in text.split()]) if text else np.array(default)


def joints(root: ET.Element = ROOT) -> dict[str, dict]:
    """Every joint: type, parent, child, origin xyz/rpy, axis, limit attributes."""
    out = {}
    for joint in root.findall("joint"):
        origin = joint.find("origin")
        axis = joint.find("axis")
        limit = joint.find("limit")
        out[joint.get("name")] = {
            "type": joint.get("type"),
            "parent": joint.find("parent").get("link"),
            "child": joint.find("child").get("link"),
            "xyz": _floats(origin.get("xyz") if origin is not None else None),
            "rpy": _floats(origin.get("rpy") if origin is not None else None),
            "axis": _floats(axis.get("xyz") if axis is not None else None, (1.0, 0.0, 0.0)),
            "limit": dict(limit.attrib) if limit is not None else {},
        }
    return out


def inertials(root: ET.Element = ROOT) -> dict[str, tuple[float, np.ndarray, np.ndarray]]:
    """link -> (mass, centre of mass in the link frame, 3x3 inertia in the link frame)."""
    out = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        origin = inertial.find("origin")
        assert np.allclose(_floats(origin.get("rpy")), 0.0), "inertia axes = link axes"
        i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
        tensor = np.array([[i["ixx"], i["ixy"], i["ixz"]],
                           [i["ixy"], i["iyy"], i["iyz"]],
                           [i["ixz"], i["iyz"], i["izz"]]])
        out[link.get("name")] = (float(inertial.find("mass").get("value")),
                                 _floats(origin.get("xyz")), tensor)
    return out


# ----------------------------------------------------------------------------- kinematics
def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation about the unit ``axis``."""
    k = axis / np.linalg.norm(axis)
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * skew + (1 - math.cos(angle)) * skew @ skew


def forward_kinematics(positions: dict[str, float], root: ET.Element = ROOT
                       ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Pose (rotation, origin) in the root frame of every link for these joint positions."""
    by_child = {j["child"]: (name, j) for name, j in joints(root).items()}
    poses: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    def pose(link: str):
        if link not in poses:
            if link not in by_child:
                poses[link] = (np.eye(3), np.zeros(3))
            else:
                name, joint = by_child[link]
                rotation, origin = pose(joint["parent"])
                local = rpy_matrix(*joint["rpy"])
                if joint["type"] in ("revolute", "continuous"):
                    local = local @ axis_angle(joint["axis"], positions[name])
                else:
                    assert joint["type"] == "fixed", name
                poses[link] = (rotation @ local, origin + rotation @ joint["xyz"])
        return poses[link]

    for link in ROOT.findall("link"):
        pose(link.get("name"))
    return poses


def core_edge(theta: np.ndarray) -> np.ndarray:
    """Cutting edge in track_center from the core: plane point -> P_s + rho d + h z."""
    plane = GEOMETRY.edge_position(*theta[1:], SCALAR)
    psi = PARAMS.zero_yaw + theta[0]
    d = np.array([math.cos(psi), math.sin(psi), 0.0])
    return np.array(PARAMS.swing_axis) + plane.real * d + plane.imag * np.array([0, 0, 1.0])


def random_poses(count: int, seed: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    members = (PARAMS.boom, PARAMS.stick, PARAMS.bucket)
    return np.column_stack([rng.uniform(-math.pi, math.pi, count)]
                           + [rng.uniform(m.angle_min, m.angle_max, count) for m in members])


def positions_of(theta) -> dict[str, float]:
    return dict(zip(JOINT_NAMES, (float(t) for t in theta)))


# ----------------------------------------------------------------------------- structure
def test_tree_has_the_contract_frames_and_one_root():
    links = [link.get("name") for link in ROOT.findall("link")]
    assert len(links) == len(set(links))
    children = {j["child"] for j in joints().values()}
    assert [link for link in links if link not in children] == [TRACK_FRAME]
    assert FRAMES | {"undercarriage", "platform", "boom", "stick", "bucket"} <= set(links)
    for name, joint in joints().items():
        assert joint["parent"] in links and joint["child"] in links, name


def test_moving_joints_are_exactly_the_published_joint_states():
    moving = [name for name, j in joints().items() if j["type"] != "fixed"]
    assert moving == list(JOINT_NAMES)
    chain = [(j["parent"], j["child"]) for j in (joints()[name] for name in JOINT_NAMES)]
    assert chain == [("undercarriage", "platform"), ("platform", "boom"),
                     ("boom", "stick"), ("stick", "bucket")]


def test_wheel_frames_sit_at_the_contract_contact_points():
    L, H = PARAMS.wheelbase, PARAMS.gauge
    poses = forward_kinematics(positions_of(np.zeros(4)))
    for wheel, (sx, sy) in WHEEL_SIGNS.items():
        joint = joints()[f"wheel_{wheel}_joint"]
        assert joint["parent"] == TRACK_FRAME and joint["type"] == "fixed"
        rotation, origin = poses[wheel_frame(wheel)]
        assert np.array_equal(origin, [sx * L / 2, sy * H / 2, 0.0])
        assert np.array_equal(rotation, np.eye(3))


def test_joint_origins_are_the_pivots_and_the_member_lengths():
    j = joints()
    swing, boom, stick, bucket = (j[name] for name in JOINT_NAMES)
    assert np.array_equal(swing["xyz"], PARAMS.swing_axis)
    assert np.array_equal(swing["rpy"], [0.0, 0.0, PARAMS.zero_yaw])
    assert np.array_equal(swing["axis"], [0.0, 0.0, 1.0])
    assert np.array_equal(boom["xyz"], [PARAMS.boom_pivot.real, 0.0, PARAMS.boom_pivot.imag])
    assert np.array_equal(stick["xyz"], [PARAMS.boom.length, 0.0, 0.0])
    assert np.array_equal(bucket["xyz"], [PARAMS.stick.length, 0.0, 0.0])
    assert np.array_equal(j["cutting_edge_joint"]["xyz"], [PARAMS.bucket.length, 0.0, 0.0])
    for joint in (boom, stick, bucket):
        assert np.array_equal(joint["rpy"], np.zeros(3))
        assert np.array_equal(joint["axis"], [0.0, -1.0, 0.0])   # n = d x z = -e


def test_joint_limits_are_the_angle_ranges():
    j = joints()
    assert j["swing_joint"]["type"] == "continuous"
    for name, member in zip(JOINT_NAMES[1:], (PARAMS.boom, PARAMS.stick, PARAMS.bucket)):
        limit = j[name]["limit"]
        assert j[name]["type"] == "revolute"
        lower, upper = float(limit["lower"]), float(limit["upper"])
        assert (lower, upper) == (member.angle_min, member.angle_max)
    for name in JOINT_NAMES:
        limit = j[name]["limit"]
        assert float(limit["effort"]) > 1e4 and 0.1 < float(limit["velocity"]) < 10.0


def test_masses_centres_and_inertia_are_the_parameters():
    found = inertials()
    assert set(found) == {link.get("name") for link in ROOT.findall("link")} - FRAMES
    expected_masses = {"undercarriage": PARAMS.undercarriage_mass,
                       "platform": PARAMS.platform_mass, "swing_motor": PARAMS.motor_mass,
                       "boom": PARAMS.boom.mass, "stick": PARAMS.stick.mass,
                       "bucket": PARAMS.bucket.mass}
    assert {name: value[0] for name, value in found.items()} == expected_masses
    # The cylinders are the only mass left out: with them, the paper's 16 950 kg.
    cylinders = sum(c.total_mass for c in (PARAMS.boom_cylinder, PARAMS.stick_cylinder,
                                           PARAMS.bucket_cylinder))
    assert sum(expected_masses.values()) + cylinders == pytest.approx(16950.0, abs=1e-9)
    assert np.array_equal(found["undercarriage"][1], PARAMS.undercarriage_com)
    assert np.array_equal(found["platform"][1], PARAMS.platform_com)
    assert np.array_equal(np.diag(found["platform"][2]), PARAMS.platform_inertia)
    for name, member in (("boom", PARAMS.boom), ("stick", PARAMS.stick),
                         ("bucket", PARAMS.bucket)):
        mass, com, tensor = found[name]
        assert np.array_equal(com, [member.com.real, 0.0, member.com.imag])   # [u, w]
        j_u, j_w, j_n = member.inertia
        assert np.array_equal(tensor, np.diag([j_u, j_n, j_w]))   # link axes (u, -n, w)


def test_every_link_with_mass_is_physical():
    for name, (mass, _com, tensor) in inertials().items():
        assert mass > 0, name
        values = np.linalg.eigvalsh(tensor)
        assert values.min() >= 0, name
        if values.max() > 0:   # triangle inequality of principal moments
            assert 2 * values.max() <= values.sum() + 1e-9, name


# ----------------------------------------------------------------------------- against the core
def test_cutting_edge_lands_where_the_core_puts_it():
    for theta in random_poses(200):
        rotation, origin = forward_kinematics(positions_of(theta))["cutting_edge"]
        assert np.abs(origin - core_edge(theta)).max() < 1e-9, theta
        # The edge frame's x is the bucket's pin-to-edge line; its y the plane's left e.
        psi = PARAMS.zero_yaw + theta[0]
        phi5 = theta[1] + theta[2] + theta[3]
        d = np.array([math.cos(psi), math.sin(psi), 0.0])
        assert np.allclose(rotation[:, 0], math.cos(phi5) * d + [0, 0, math.sin(phi5)],
                           atol=1e-12)
        assert np.allclose(rotation[:, 1], [-math.sin(psi), math.cos(psi), 0], atol=1e-12)


def test_contract_swing_sense_and_digging_side():
    rest = [0.3, -1.6, -1.0]
    edge0 = forward_kinematics(positions_of([0.0, *rest]))["cutting_edge"][1]
    edge30 = forward_kinematics(positions_of([math.radians(30), *rest]))["cutting_edge"][1]
    assert edge0[1] > PARAMS.gauge / 2 and abs(edge0[0]) < 1e-9   # left, over rail A-C
    assert edge30[0] < -1.0                                        # towards the rear, A


def test_positive_joint_positions_turn_the_outer_end_up():
    """With each member horizontal and outward, a positive joint step raises its tip."""
    step = 1e-3
    for index, child in ((1, "stick"), (2, "bucket"), (3, "cutting_edge")):
        theta = np.zeros(4)
        before = forward_kinematics(positions_of(theta))[child][1]
        theta[index] += step
        after = forward_kinematics(positions_of(theta))[child][1]
        assert after[2] > before[2] + 0.5 * step, child


def _scaled_cylinders(factor: float):
    flat = dict(PARAMS.flat)
    for prefix in ("boom_cylinder", "stick_cylinder", "bucket_cylinder"):
        flat[f"{prefix}.mass"] = factor * flat[f"{prefix}.mass"]
    return params_from_flat(flat)


def _core_loads_without_cylinders(theta, rate, accel):
    """The core's total load (W = 0) less the cylinders' weight terms: they are linear in
    the cylinder masses, so 2*load(m) - load(2m) drops them exactly."""
    loads = [Dynamics(p).evaluate(tuple(theta), tuple(rate), tuple(accel), SCALAR,
                                  digging_force=(0.0, 0.0, 0.0))
             for p in (PARAMS, _scaled_cylinders(2.0))]
    force = 2 * np.array(loads[0].force) - np.array(loads[1].force)
    moment = 2 * np.array(loads[0].moment) - np.array(loads[1].moment)
    return force, moment


def _urdf_loads(theta, rate, accel, step: float = 1e-3):
    """Newton-Euler load on the track of the URDF's rigid bodies moving along
    theta(t) = theta + rate t + accel t^2/2, by 5-point differences of the URDF's FK."""
    gravity = np.array(PARAMS.gravity)
    offsets = np.array([-2, -1, 0, 1, 2]) * step
    samples = [forward_kinematics(positions_of(theta + rate * t + 0.5 * accel * t * t))
               for t in offsets]
    first = np.array([1, -8, 0, 8, -1]) / (12 * step)
    second = np.array([-1, 16, -30, 16, -1]) / (12 * step * step)
    force, moment = np.zeros(3), np.zeros(3)
    for link, (mass, com_local, tensor) in inertials().items():
        rotations = np.array([s[link][0] for s in samples])
        points = np.array([s[link][1] + s[link][0] @ com_local for s in samples])
        rotation, point = rotations[2], points[2]
        acceleration = np.tensordot(second, points, axes=1)
        r_dot = np.tensordot(first, rotations, axes=1)
        r_ddot = np.tensordot(second, rotations, axes=1)
        omega_hat = r_dot @ rotation.T
        eps_hat = r_ddot @ rotation.T + r_dot @ r_dot.T
        omega = _vee(omega_hat)
        eps = _vee(eps_hat)
        inertia = rotation @ tensor @ rotation.T
        f = mass * (gravity - acceleration)
        force += f
        moment += np.cross(point, f) - (inertia @ eps + np.cross(omega, inertia @ omega))
    return force, moment


def _vee(matrix: np.ndarray) -> np.ndarray:
    skew = 0.5 * (matrix - matrix.T)
    return np.array([skew[2, 1], skew[0, 2], skew[1, 0]])


def test_urdf_inertials_give_the_cores_loads_on_the_track():
    """Masses, centres of mass and inertia tensors of the URDF, moved by its own joints,
    put the same force and moment about O on the track as the core's Newton-Euler sums."""
    rng = np.random.default_rng(11)
    weight = PARAMS.total_mass * 9.81
    for theta in random_poses(6, seed=3):
        rate = rng.uniform(-0.8, 0.8, 4)
        accel = rng.uniform(-2.0, 2.0, 4)
        core_force, core_moment = _core_loads_without_cylinders(theta, rate, accel)
        force, moment = _urdf_loads(theta, rate, accel)
        assert np.abs(force - core_force).max() < 1e-6 * weight, (theta, force, core_force)
        assert np.abs(moment - core_moment).max() < 1e-5 * weight, (theta, moment,
                                                                    core_moment)


def test_other_parameters_move_the_frames_with_them():
    flat = dict(PARAMS.flat)
    flat.update({"support.wheelbase": 6.0, "support.gauge": 1.0, "swing.zero_yaw": -0.4,
                 "swing.axis": [0.5, -0.1, 1.1], "bucket.length": 1.5})
    params = params_from_flat(flat)
    root = ET.fromstring(urdf_from_params(params))
    j = joints(root)
    assert np.array_equal(j["wheel_d_joint"]["xyz"], [3.0, -0.5, 0.0])
    assert np.array_equal(j["swing_joint"]["rpy"], [0.0, 0.0, -0.4])
    assert np.array_equal(j["cutting_edge_joint"]["xyz"], [1.5, 0.0, 0.0])


# ----------------------------------------------------------------------------- command line
# ``railload urdf`` through main(argv) (the ``railload`` fixture).
def test_cli_prints_the_urdf(railload):
    result = railload("urdf")
    assert result.returncode == 0, result.stderr
    root = ET.fromstring(result.stdout)
    assert root.tag == "robot"
    assert [n for n, j in joints(root).items() if j["type"] != "fixed"] == list(JOINT_NAMES)
    assert result.stdout == urdf_from_params(PARAMS, source="excavator_17t.yaml")


def test_cli_writes_out_file(railload, tmp_path):
    out = tmp_path / "excavator.urdf"
    result = railload("urdf", "--params", str(REPO_ROOT / "config" / "excavator_17t.yaml"),
                      "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""
    assert ET.parse(out).getroot().get("name")


@pytest.mark.parametrize("content", [
    "/**:\n  ros__parameters:\n    boom: [unclosed\n",                 # not YAML
    "just_a_string\n",                                                  # no parameters
    None,                                                               # a bad value
])
def test_cli_fails_in_one_line_on_a_bad_parameter_file(railload, tmp_path, content):
    path = tmp_path / "broken.yaml"
    if content is None:
        text = (REPO_ROOT / "config" / "excavator_17t.yaml").read_text()
        text = text.replace("length: 5.0 ", "length: -5.0 ")
        assert "-5.0" in text
        content = text
    path.write_text(content)
    with pytest.raises(ParameterError):
        load_params(path)
    result = railload("urdf", "--params", str(path))
    assert result.returncode != 0
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railload urdf: error:"), result.stderr


def test_cli_fails_in_one_line_on_an_unwritable_out_file(railload, tmp_path):
    result = railload("urdf", "--out", str(tmp_path / "no_such_folder" / "excavator.urdf"))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railload urdf: error:"), result.stderr


def test_cli_fails_in_one_line_on_a_missing_file(railload, tmp_path):
    result = railload("urdf", "--params", str(tmp_path / "nowhere.yaml"))
    assert result.returncode != 0
    assert len(result.stderr.strip().splitlines()) == 1


def test_cli_prefixes_every_link_and_hangs_the_tree_under_a_parent(railload):
    result = railload("urdf", "--frame-prefix", "excavator_7/", "--parent-frame", "base_link",
                      "--mount-xyz", "0", "0", "0.4")
    assert result.returncode == 0, result.stderr
    root = ET.fromstring(result.stdout)
    links = {link.get("name") for link in root.findall("link")}
    assert links - {"base_link"} == {f"excavator_7/{name}" for name in
                                     (link.get("name") for link in ROOT.findall("link"))}
    # The joints keep their names: joint_states names them.
    moving = [n for n, j in joints(root).items() if j["type"] != "fixed"]
    assert moving == list(JOINT_NAMES)
    mount = joints(root)[f"excavator_7/{TRACK_FRAME}_mount"]
    assert mount["parent"] == "base_link" and mount["child"] == f"excavator_7/{TRACK_FRAME}"
    np.testing.assert_allclose(mount["xyz"], (0.0, 0.0, 0.4))


@pytest.mark.parametrize("option, value", [("--frame-prefix", "/excavator_7/"),
                                           ("--frame-prefix", "excavator 7/"),
                                           ("--parent-frame", "/base_link"),
                                           ("--parent-frame", "vehicle/")])
def test_cli_refuses_a_frame_tf2_would_not_take_in_one_line(railload, option, value):
    result = railload("urdf", option, value)
    assert result.returncode == 2 and result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railload urdf: error:"), result.stderr


def test_cli_rviz_writes_the_config_of_a_prefix(railload, tmp_path):
    import yaml

    out = tmp_path / "excavator_7.rviz"
    result = railload("rviz", "--frame-prefix", "excavator_7/", "--out", str(out))
    assert result.returncode == 0, result.stderr
    config = yaml.safe_load(out.read_text(encoding="utf-8"))
    assert config["Visualization Manager"]["Global Options"]["Fixed Frame"] == \
        f"excavator_7/{TRACK_FRAME}"
    bad = railload("rviz", "--frame-prefix", "/x/")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
