# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The CSV of ``railload analyze --csv``: one row per ``strokes`` sample.

The leading columns are the contract's (docs/interfaces.md), in its order:
:data:`CONTRACT_COLUMNS`.  :data:`EXTRA_COLUMNS` follow:

* ``Q_paper_a..d`` the paper's split (eq. 13-14, clipped at 0), ``Q_rigid_a..d`` the
  three-point split, ``Qs_a..d`` the static vertical loads (from F_Is, M_Is), ``X_a..d``
  the longitudinal wheel forces [N];
* ``margin`` the stability margin [m], ``cop_x cop_y`` the centre of pressure [m];
* ``YQ_a..d`` Y/Q, ``dQQ_a..d`` the unloading (Q_static - Q)/Q_static [-];
* ``tau2..tau5`` the actuator torques from the pressures [N*m], ``w_residual`` the RMS
  residual of the joint equations behind W [N*m];
* ``valid`` (input valid and fresh), ``primed`` (rates known) as 0/1, ``phase`` the
  task's phase: 0 digging, 1 lift, 2 swing_out, 3 unload, 4 swing_back, -1 unknown.

Values are SI; unknown values are ``nan``.
"""

from __future__ import annotations

from os import PathLike
from pathlib import Path

import numpy as np

from railload_ros.core.names import WHEELS

from .bag_analysis import Analysis

_JOINTS = ("2", "3", "4", "5")
_XYZ = ("x", "y", "z")

#: The contract's columns, in its order.
CONTRACT_COLUMNS: tuple[str, ...] = (
    ("t",)
    + tuple(f"theta{j}" for j in _JOINTS)
    + tuple(f"dtheta{j}" for j in _JOINTS)
    + tuple(f"ddtheta{j}" for j in _JOINTS)
    + tuple(f"tip_{c}" for c in _XYZ)
    + tuple(f"W_{c}" for c in _XYZ)
    + tuple(f"F_{c}" for c in _XYZ) + tuple(f"M_{c}" for c in _XYZ)
    + tuple(f"Fs_{c}" for c in _XYZ) + tuple(f"Ms_{c}" for c in _XYZ)
    + tuple(f"Q_{w}" for w in WHEELS) + tuple(f"Y_{w}" for w in WHEELS)
    + ("lift_off",)
)

#: The columns after the contract's.
EXTRA_COLUMNS: tuple[str, ...] = (
    tuple(f"Q_paper_{w}" for w in WHEELS) + tuple(f"Q_rigid_{w}" for w in WHEELS)
    + tuple(f"Qs_{w}" for w in WHEELS) + tuple(f"X_{w}" for w in WHEELS)
    + ("margin", "cop_x", "cop_y")
    + tuple(f"YQ_{w}" for w in WHEELS) + tuple(f"dQQ_{w}" for w in WHEELS)
    + tuple(f"tau{j}" for j in _JOINTS)
    + ("w_residual", "valid", "primed", "phase")
)

COLUMNS: tuple[str, ...] = CONTRACT_COLUMNS + EXTRA_COLUMNS
#: Columns that hold whole numbers (0/1 flags and the phase index).
INTEGER_COLUMNS = frozenset({"lift_off", "valid", "primed", "phase"})


def table(analysis: Analysis) -> np.ndarray:
    """The CSV's values: an (N, len(COLUMNS)) float array in :data:`COLUMNS` order."""
    r = analysis.result
    blocks = [
        analysis.t[:, None], r.theta, r.rate, r.accel, r.edge, r.digging_force,
        r.force, r.moment, r.static_force, r.static_moment, r.q, r.y,
        r.lift_off[:, None],
        r.q_paper, r.q_rigid, r.static_q, r.wheel_force[:, :, 0],
        r.margin[:, None], r.cop, r.y_over_q, r.unloading, r.torque,
        r.w_residual[:, None], r.valid[:, None], r.primed[:, None],
        analysis.phases.labels[:, None],
    ]
    values = np.concatenate([np.asarray(block, dtype=float).reshape(len(analysis.t), -1)
                             for block in blocks], axis=1)
    assert values.shape[1] == len(COLUMNS)
    return values


def row_format() -> str:
    """The printf format of one row (t to the microsecond, 7 significant digits)."""
    parts = []
    for name in COLUMNS:
        if name == "t":
            parts.append("%.6f")
        elif name in INTEGER_COLUMNS:
            parts.append("%.0f")
        else:
            parts.append("%.7g")
    return ",".join(parts)


def write_csv(path: str | PathLike[str], analysis: Analysis) -> int:
    """Write the CSV (a header line, then one row per sample); return the rows written.

    Raises:
        OSError: the file cannot be written.
    """
    values = table(analysis)
    fmt = row_format()
    with Path(path).open("w", encoding="ascii", newline="\n") as out:
        out.write(",".join(COLUMNS) + "\n")
        chunk = 20000
        for begin in range(0, len(values), chunk):
            rows = values[begin:begin + chunk].tolist()
            out.write("\n".join([fmt % tuple(row) for row in rows]))
            out.write("\n")
    return len(values)
