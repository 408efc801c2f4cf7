# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The fitted parameters -> a parameter file every node loads, saying what was fitted.

The fit's standard parameters (about the joints) go back to the file's form: a
member's mass m, centre of mass c = s / m and principal inertias about the centre of
mass J = I_O - m (|c|^2 1 - c c^T) (the product I_uw the file cannot hold is reported
if it is not small); the platform's J_z from its inertia about the swing axis; a
drive's cylinder mass = total / count; friction as fitted (never below 0); the test
load's centre as ``bucket.payload_com``; the swing drive's efficiencies from its two
gains (eta_m = a eta_m0, eta_b = 1 / (b eta_m0), :mod:`.regressor`).  The file
is the nominal file's text with each changed value replaced and its comment saying
``fitted by railload calibrate`` (or ``near prior`` when the recordings did not excite
it), the nominal value, and, in the header, the recordings it came from.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from railload_ros.calibration.fit import FitResult
from railload_ros.core.params import flatten, MachineParams, params_from_flat


@dataclass
class Fitted:
    """New values by dotted name, whether each was excited, and remarks."""

    values: dict[str, object] = field(default_factory=dict)
    excited: dict[str, bool] = field(default_factory=dict)
    remarks: list[str] = field(default_factory=list)


def fitted_values(params: MachineParams, arm: FitResult, base: FitResult | None) -> Fitted:
    """The file's values from the fit results (module docstring)."""
    out = Fitted()
    get = arm.value

    def excited(*names: str) -> bool:
        return any(bool(arm.excited[arm.names.index(n)]) for n in names)

    for name in ("boom", "stick", "bucket"):
        m, s_u, s_w = get(f"{name}.m"), get(f"{name}.s_u"), get(f"{name}.s_w")
        i_uu, i_ww, i_nn, i_uw = (get(f"{name}.{k}") for k in ("I_uu", "I_ww", "I_nn", "I_uw"))
        c_u, c_w = s_u / m, s_w / m
        inertia = [i_uu - m * c_w ** 2, i_ww - m * c_u ** 2, i_nn - m * (c_u ** 2 + c_w ** 2)]
        product = i_uw + m * c_u * c_w
        if abs(product) > 0.2 * min(inertia[0:2]) and abs(product) > 1.0:
            out.remarks.append(f"{name}: fitted product of inertia J_uw = {product:.3g} kg*m^2 "
                               "is not small; the file holds principal moments only")
        nominal_inertia = getattr(params, name).inertia
        if not _valid_inertia(inertia):
            # Keep the in-plane moment J_n (what the joints see) and give J_u, J_w the
            # nominal file's proportions to it: physical by construction.
            j_n = max(inertia[2], 0.0) or nominal_inertia[2]
            scale = j_n / nominal_inertia[2]
            out.remarks.append(f"{name}.inertia: fitted {np.round(inertia, 1).tolist()} is not "
                               f"physical; J_n kept, J_u and J_w the nominal ones x {scale:.3f}")
            inertia = [nominal_inertia[0] * scale, nominal_inertia[1] * scale, j_n]
        out.values[f"{name}.mass"] = m
        out.values[f"{name}.com"] = [c_u, c_w]
        out.values[f"{name}.inertia"] = inertia
        out.excited[f"{name}.mass"] = excited(f"{name}.m")
        out.excited[f"{name}.com"] = excited(f"{name}.s_u", f"{name}.s_w")
        out.excited[f"{name}.inertia"] = excited(*(f"{name}.{k}" for k in
                                                   ("I_uu", "I_ww", "I_nn")))
    out.values["bucket.payload_com"] = [get("bucket.payload_u"), get("bucket.payload_w")]
    out.excited["bucket.payload_com"] = excited("bucket.payload_u", "bucket.payload_w")
    for index, drive in enumerate(("boom_cylinder", "stick_cylinder", "bucket_cylinder")):
        cylinder = params.cylinders[index]
        out.values[f"{drive}.mass"] = max(get(f"{drive}.mass_total"), 1.0) / cylinder.count
        out.excited[f"{drive}.mass"] = excited(f"{drive}.mass_total")
    for drive in ("boom_cylinder", "stick_cylinder", "bucket_cylinder"):
        out.values[f"{drive}.force_offset"] = get(f"{drive}.force_offset")
        out.excited[f"{drive}.force_offset"] = excited(f"{drive}.force_offset")
    motoring = params.swing_efficiency * get("swing.motoring_gain")
    braking = 1.0 / (params.swing_efficiency * max(get("swing.braking_gain"), 1e-3))
    for name, value, high in (("swing.efficiency", motoring, 1.0),
                              ("swing.braking_efficiency", braking, 2.0)):
        if not 0.01 <= value <= high:
            out.remarks.append(f"{name}: fitted {value:.3g} is outside 0.01..{high:g}: "
                               "clipped")
        out.values[name] = min(max(value, 0.01), high)
    out.excited["swing.efficiency"] = excited("swing.motoring_gain")
    out.excited["swing.braking_efficiency"] = excited("swing.braking_gain")
    out.values["swing.torque_offset"] = get("swing.torque_offset")
    out.excited["swing.torque_offset"] = excited("swing.torque_offset")
    for drive in ("swing", "boom_cylinder", "stick_cylinder", "bucket_cylinder"):
        for kind in ("friction_coulomb", "friction_viscous"):
            value = get(f"{drive}.{kind}")
            if value < 0.0:
                out.remarks.append(f"{drive}.{kind}: fitted {value:.3g} < 0 (no friction to "
                                   "see): set to 0")
            out.values[f"{drive}.{kind}"] = max(value, 0.0)
            out.excited[f"{drive}.{kind}"] = excited(f"{drive}.{kind}")
    platform_mass, platform_com = params.platform_mass, list(params.platform_com)
    if base is not None:
        m_u, m_p = base.value("undercarriage.mass"), base.value("platform.mass")
        com_u = list(params.undercarriage_com)
        com_u[0:2] = [base.value("undercarriage.s_x") / m_u, base.value("undercarriage.s_y") / m_u]
        platform_mass = m_p
        platform_com[0:2] = [base.value("platform.s_rho") / m_p,
                             base.value("platform.s_lateral") / m_p]
        ok = dict(zip(base.names, base.excited))
        out.values.update({"undercarriage.mass": m_u, "undercarriage.com": com_u,
                           "platform.mass": m_p, "platform.com": platform_com})
        out.excited.update({
            "undercarriage.mass": ok["undercarriage.mass"],
            "undercarriage.com": ok["undercarriage.s_x"] or ok["undercarriage.s_y"],
            "platform.mass": ok["platform.mass"],
            "platform.com": ok["platform.s_rho"] or ok["platform.s_lateral"]})
    rho, lateral, _ = platform_com
    m_rho, m_lat, _ = params.motor_position
    j_z = (get("platform.I_zz_axis") - platform_mass * (rho ** 2 + lateral ** 2)
           - params.motor_mass * (m_rho ** 2 + m_lat ** 2))
    j_d, j_e, _ = params.platform_inertia
    if j_z <= 0.0:
        out.remarks.append(f"platform.inertia: fitted J_z = {j_z:.4g} kg*m^2 <= 0; the nominal "
                           "one kept")
        j_z = params.platform_inertia[2]
    if j_d + j_e < j_z:
        # Only J_z enters the model; J_d, J_e grow to keep the tensor physical.
        scale = 1.001 * j_z / (j_d + j_e)     # a margin for the rounding in the file
        j_d, j_e = j_d * scale, j_e * scale
        out.remarks.append(f"platform.inertia: J_d, J_e x {scale:.3f} to stay physical with "
                           f"the fitted J_z = {j_z:.4g} kg*m^2 (the model uses J_z only)")
    out.values["platform.inertia"] = [j_d, j_e, j_z]
    out.excited["platform.inertia"] = excited("platform.I_zz_axis")
    return out


def _valid_inertia(inertia) -> bool:
    a, b, c = inertia
    return min(inertia) >= 0 and a + b >= c and b + c >= a and a + c >= b


def _literal(value) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    return f"{float(value):.6g}" if abs(float(value)) >= 1e-3 or value == 0 else f"{value:.4e}"


def write_parameter_file(nominal_path: str | Path, out_path: str | Path, fitted: Fitted,
                         header: list[str]) -> None:
    """Write the nominal file with the fitted values (module docstring).

    Raises:
        ParameterError: the result would not load (it is then not written).
    """
    text = Path(nominal_path).read_text()
    lines = text.splitlines()
    stack: list[tuple[int, str]] = []
    seen: set[str] = set()
    result = []
    skipping = False
    for line in lines:
        if skipping and re.match(r"^\s{8,}#", line):
            continue              # the replaced value's comment continues: it is stale
        skipping = False
        match = re.match(r"^(\s*)([A-Za-z_]\w*):(\s*)([^#]*?)(\s*)(#.*)?$", line)
        if not match:
            result.append(line)
            continue
        indent, key, value = len(match.group(1)), match.group(2), match.group(4)
        while stack and stack[-1][0] >= indent:
            stack.pop()
        if not value:
            stack.append((indent, key))
            result.append(line)
            section = ".".join(k for _, k in stack if k not in ("/**", "ros__parameters"))
            # Fitted keys the file does not have (friction in an older file): add them.
            for name in fitted.values:
                prefix, _, leaf = name.rpartition(".")
                if prefix == section and not _has_key(lines, line, leaf, indent):
                    result.append(_line(indent + 2, leaf, name, fitted, "0 (absent)"))
                    seen.add(name)
            continue
        name = ".".join([k for _, k in stack if k not in ("/**", "ros__parameters")] + [key])
        if name in fitted.values and name not in seen:
            unit = re.match(r"#\s*(\[[^\]]*\])", match.group(6) or "")
            result.append(_line(indent, key, name, fitted, value.strip(),
                                unit.group(1) if unit else ""))
            seen.add(name)
            skipping = True
        else:
            result.append(line)
    body = "\n".join(result) + "\n"
    document = yaml.safe_load(body)
    block = next(v["ros__parameters"] for v in document.values()
                 if isinstance(v, dict) and "ros__parameters" in v)
    params_from_flat(flatten(block))          # raises ParameterError if it would not load
    Path(out_path).write_text("\n".join(f"# {h}" for h in header) + "\n" + body)


def _has_key(lines: list[str], section_line: str, leaf: str, indent: int) -> bool:
    start = lines.index(section_line) + 1
    for line in lines[start:]:
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if len(line) - len(line.lstrip()) <= indent:
            return False
        if stripped.startswith(f"{leaf}:"):
            return True
    return False


def _line(indent: int, key: str, name: str, fitted: Fitted, nominal: str,
          unit: str = "") -> str:
    how = ("fitted by railload calibrate" if fitted.excited.get(name)
           else "near prior (not excited)")
    return (f"{' ' * indent}{key}: {_literal(fitted.values[name])}  # {unit + ' ' if unit else ''}"
            f"{how}; nominal {nominal}")

