# SPDX-License-Identifier: GPL-2.0-or-later
"""The DCT powertrain simulator (sift::sim) from Python, through the code of ``sift simulate``
and ``sift modes``: the same defaults, the same channels, the same manifest.

Functions: sweep, shift, sequence, steady (time simulations), modes, frf.

Each scenario returns (columns, manifest): columns a dict of 1-D float64 arrays named as the
CLI's trace columns (time_s, theta_/omega_/accel_<dof> in rad, rad/s, rad/s^2, twist_*,
torque_* in N m, slip_*, rpm), manifest the dict ``sift simulate`` writes to
<trace>.manifest.json (sample rate, units, rpm track, gears, shifts, clutch events, solver
statistics, parameters). Options common to every scenario:

    fs          output sample rate, Hz (default 10000)
    duration    simulated seconds (default: the scenario's)
    config      a powertrain configuration file (JSON/TOML; default the paper's Table 1-3)
    variant     inertia variant, "consistent" (default) or "paper"
    excitation  "physical" or "paper-literal" (default: the configuration's)
    road        "balance" (default), "eq14" or "none"
    rtol, atol  solver tolerances
    integrator  "auto" (default: explicit Runge-Kutta without clutches, BDF with them), "bdf"
                (CVODE) or "erk" (ARKODE); the manifest's solver.integrator says which ran
    channels    comma-separated channels to keep (default all)
    absorber_node, absorber_scheme, absorber_order, absorber_frequency: a tuned absorber

ValueError on a bad option (the CLI's message), RuntimeError when the solver fails.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _sift

Trace = Tuple[Dict[str, np.ndarray], Dict[str, Any]]


def _run(scenario: str, **options) -> Trace:
    columns, manifest = _sift.simulate(scenario, options)
    return dict(columns), json.loads(manifest)


def sweep(gear: int = 2, rpm: str = "1500:4500", **options) -> Trace:
    """An engine-speed ramp in one gear (``sift simulate sweep``), rpm "FROM:TO" over the run
    (default 30 s)."""
    return _run("sweep", gear=gear, rpm=str(rpm), **options)


def shift(from_gear: int = 2, to_gear: int = 3, shift_at: float = 0.5, rpm="1500",
          **options) -> Trace:
    """One dual-clutch shift (``sift simulate shift``): odd <-> even gears, the torque phase
    starting at shift_at s; rpm a speed or "FROM:TO"."""
    return _run("shift", from_gear=from_gear, to_gear=to_gear, shift_at=shift_at, rpm=str(rpm),
                **options)


def sequence(gears: str = "1,2,3,4,5,6", shift_at: float = 0.5,
             interval: Optional[float] = None, rpm="1500", **options) -> Trace:
    """A shift sequence (``sift simulate sequence``), one shift every interval s."""
    return _run("sequence", gears=gears, shift_at=shift_at, interval=interval, rpm=str(rpm),
                **options)


def steady(gear: int = 2, rpm: float = 1500.0, **options) -> Trace:
    """Constant engine speed in one gear (``sift simulate steady``, default 2 s)."""
    return _run("steady", gear=gear, rpm=f"{rpm:.17g}", **options)


def modes(gear="all", variant: str = "consistent", rpm: float = 1500.0,
          **options) -> Dict[str, Any]:
    """Natural frequencies, damping and mode shapes per gear, as ``sift modes --json``:
    {variant, config, gears: [{gear, dofs, modes: [...], frequency_hz, damping,
    damping_paper}]} where the last three are arrays over the modes (Hz; ratios, not %;
    damping_paper NaN where not finite)."""
    report = json.loads(_sift.modes(str(gear), float(rpm), dict(variant=variant, **options)))
    for g in report["gears"]:
        g["frequency_hz"] = np.array([m["frequency_hz"] for m in g["modes"]])
        g["damping"] = np.array([m["damping"] for m in g["modes"]])
        g["damping_paper"] = np.array([np.nan if m["damping_paper"] is None
                                       else m["damping_paper"] for m in g["modes"]])
    return report


def frf(gear=3, input: str = "J1", output: str = "J2-J1", quantity: str = "angle",
        fmin: float = 1.0, fmax: float = 1000.0, points: int = 1000, log: bool = False,
        **options) -> Dict[str, np.ndarray]:
    """The frequency response output / input torque in one gear, as ``sift frf``: a dict of
    the CLI's columns freq_hz, magnitude, phase_deg, real, imag (rad/(N m) for an angle; per s
    and s^2 for velocity and acceleration). input a node (J1, ...), output NODE or NODE-NODE;
    fmin < fmax in Hz, points >= 2, log spacing or linear; rpm tunes an rpm-following
    absorber."""
    return dict(_sift.frf(dict(gear=str(gear), input=input, output=output, quantity=quantity,
                               fmin=float(fmin), fmax=float(fmax), points=int(points),
                               log=bool(log), **options)))
