"""Identification from a log to a robot file: the whole run, its report and figures.

:func:`identify` prepares the log (:mod:`.log`), stacks the regressor, and runs
OLS, WLS and the physically consistent estimate (:mod:`.estimate`), the latter
twice: free (the base parameters reported) and with the centres of mass on the
link axes and at P (``axis_com``, the form a robot file can hold). The robot
file (:func:`robot_geometry`) is the nominal geometry with the identified
per-leg mass data in ``[legs]`` and the identified platform mass and inertia.
Standard parameters the torques cannot see (an active link's mass and first
moment, and how the lumped masses split between links and platform) are the
ones nearest the nominal geometry that reproduce the identified base parameters
exactly and are physically consistent (:func:`ansmc.identify.estimate.consistent`).

Validation: the torque the estimate predicts against the measured (filtered)
torque on held-out data: another log, or else the last quarter of the log,
which is then left out of the fit. Figures of merit: per joint
``RMS(predicted - measured) / RMS(measured)``.

A base parameter counts as *well excited* when its WLS relative standard
deviation ``std / |beta|`` is at most :data:`WELL_EXCITED`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np

from ansmc.derive.regressor import PARAMETER_NAMES, regressor_function, standard_parameters
from ansmc.geometry import Geometry, Link, Platform
from ansmc.identify.base import BASE_NAMES, base_map, base_regressor
from ansmc.identify.estimate import (Estimate, consistent, is_feasible, ols, pseudo_inertia, rows_in_motion,
                                     stacked_regressor, wls)
from ansmc.identify.log import FilterOptions, JointLog, Samples, prepare
from ansmc.outputs import write_json

__all__ = ["WELL_EXCITED", "Identification", "identify", "robot_geometry", "write_report", "validation_errors",
           "accuracy"]

#: Largest WLS relative standard deviation of a well-excited base parameter.
WELL_EXCITED = 0.015


@dataclass(frozen=True)
class Identification:
    """The result of :func:`identify`.

    Attributes
    ----------
    geom : Geometry
        The nominal geometry.
    estimates : dict of str to Estimate
        ``OLS``, ``WLS``, ``consistent``, ``robot`` (consistent with ``axis_com``).
    ols_feasible : (bool, str)
        Whether physically consistent parameters reproduce the OLS base parameters.
    validation : dict of str to numpy.ndarray
        Per estimate, the relative RMS torque error per joint on the held-out data (3,).
    held_out : Samples
    predicted : dict of str to numpy.ndarray
        Per estimate, the predicted held-out torques (n, 3).
    robot : Geometry
        The identified robot.
    friction : dict
        ``viscous`` and ``coulomb`` (3 each) of the robot estimate.
    timings : dict of str to float
        s per step.

    Examples
    --------
    :func:`identify` on a noise-free log (about 1.5 s):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.identify import identify
    >>> ident = identify(geom, log)
    >>> sorted(ident.estimates), ident.robot.name, [round(v, 6) for v in ident.friction["viscous"]]
    (['OLS', 'WLS', 'consistent', 'robot'], 'table_i_identified', [2.0, 2.0, 2.0])
    >>> int(ident.well_excited().sum()), float(max(ident.validation["WLS"])) < 1e-9
    (16, True)
    """

    geom: Geometry
    estimates: dict[str, Estimate]
    ols_feasible: tuple[bool, str]
    validation: dict[str, np.ndarray]
    held_out: Samples
    predicted: dict[str, np.ndarray]
    robot: Geometry
    friction: dict[str, list[float]]
    timings: dict[str, float]

    def well_excited(self) -> np.ndarray:
        """Mask (19,) of the well-excited base parameters (WLS).

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.identify import JointLog
        >>> geom = ansmc.Geometry.table_i()
        >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
        >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
        >>> X = geom.home + a * np.sin(w * t[:, None])
        >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
        >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
        >>> from ansmc.identify import BASE_NAMES, identify
        >>> mask = identify(geom, log).well_excited()
        >>> mask.shape, [name for name, ok in zip(BASE_NAMES, mask) if not ok]
        ((19,), ['MY_p1', 'MY_p2', 'MY_p3'])
        """
        e = self.estimates["WLS"]
        return e.std <= WELL_EXCITED * np.abs(e.beta)


def validation_errors(W_b: np.ndarray, tau: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """``RMS(W_b beta - tau) / RMS(tau)`` per joint, (3,).

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import validation_errors
    >>> W_b = np.ones((4, 3, 19))
    >>> tau = W_b @ np.ones(19)
    >>> validation_errors(W_b, tau, np.ones(19)), validation_errors(W_b, tau, 1.1 * np.ones(19)).round(3)
    (array([0., 0., 0.]), array([0.1, 0.1, 0.1]))
    """
    return np.sqrt(np.mean((W_b @ beta - tau) ** 2, axis=0) / np.mean(tau ** 2, axis=0))


def accuracy(ident: Identification, truth: np.ndarray, method: str = "WLS") -> dict[str, object]:
    """How close an estimate is to known true base parameters (for data a simulator wrote).

    Returns
    -------
    dict
        ``well_excited`` (names), ``inertial_max`` (largest relative error of the well-excited
        inertial base parameters), ``friction_max`` (of the six friction coefficients),
        ``held_out_max`` (largest relative RMS torque error on the held-out data), and
        ``relative`` (name -> relative error, None where the true value is 0).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.derive import standard_parameters
    >>> from ansmc.identify import accuracy, base_map, identify
    >>> result = accuracy(identify(geom, log), base_map(geom) @ standard_parameters(geom))
    >>> result["inertial_max"] < 1e-6, result["friction_max"] < 1e-6, len(result["well_excited"])
    (True, True, 16)
    """
    beta = ident.estimates[method].beta
    rel = {n: (float((b - t) / abs(t)) if t != 0 else None) for n, b, t in zip(BASE_NAMES, beta, truth)}
    well = [n for n, w in zip(BASE_NAMES, ident.well_excited()) if w]
    inertial = [abs(rel[n]) for n in well if not n.startswith("F") and rel[n] is not None]
    return {"well_excited": well, "inertial_max": max(inertial), "relative": rel,
            "friction_max": max(abs(rel[n]) for n in BASE_NAMES if n.startswith("F")),
            "held_out_max": float(np.max(ident.validation[method]))}


def robot_geometry(geom: Geometry, standard: np.ndarray, name: str | None = None) -> Geometry:
    """The robot file of standard parameters with the centres of mass on the link axes and at P.

    Per leg ``mass = M``, ``com = MX / M``, ``inertia = ZZ - MX^2 / M`` in ``[legs]``
    (the shared tables take the means); the platform's mass and inertia about P.

    Examples
    --------
    The nominal standard parameters give back the nominal robot, with its legs in ``[legs]``:

    >>> import ansmc
    >>> from ansmc.derive import standard_parameters
    >>> from ansmc.identify import robot_geometry
    >>> geom = ansmc.Geometry.table_i()
    >>> robot = robot_geometry(geom, standard_parameters(geom))
    >>> robot.name, round(robot.active_link.mass, 6) == geom.active_link.mass, round(robot.platform.inertia, 9)
    ('table_i_identified', True, 0.0060742)
    >>> dict(robot.legs)["active_mass"]
    (0.5028, 0.5028, 0.5028)
    """
    def link(b: int, length: float) -> Link:
        zz, mx, _my, m = standard[4 * b:4 * b + 4]
        return Link(length, float(m), float(mx / m), float(zz - mx * mx / m))

    actives = [link(b, geom.active_link.length) for b in range(3)]
    passives = [link(3 + b, geom.passive_link.length) for b in range(3)]
    legs = {}
    for part, links in (("active", actives), ("passive", passives)):
        for key in ("mass", "com", "inertia"):
            legs[f"{part}_{key}"] = tuple(getattr(lk, key) for lk in links)

    def mean(links: list[Link], length: float) -> Link:
        return Link(length, *(float(np.mean([getattr(lk, k) for lk in links])) for k in ("mass", "com", "inertia")))

    plat = geom.platform
    return replace(geom, name=name or f"{geom.name}_identified",
                   platform=Platform(plat.circumradius, plat.vertex_angles_deg, float(standard[27]),
                                     float(standard[24] - (standard[25] ** 2 + standard[26] ** 2) / standard[27])),
                   active_link=mean(actives, geom.active_link.length),
                   passive_link=mean(passives, geom.passive_link.length),
                   legs=tuple(sorted(legs.items())))


def identify(geom: Geometry, log: JointLog, validation_log: JointLog | None = None,
             filter_options: FilterOptions = FilterOptions(), nominal_friction: tuple[float, float] = (2.0, 0.01),
             progress: Callable[[str], None] | None = None) -> Identification:
    """Identify the robot from a log (see the module docstring).

    Parameters
    ----------
    geom : Geometry
        The nominal robot: its kinematics are taken as known; its mass data is the
        target of the filling of non-identifiable parameters.
    log : JointLog
    validation_log : JointLog, optional
        Held-out data; default the last quarter of ``log``.
    filter_options : FilterOptions
    nominal_friction : (float, float)
        Nominal viscous and Coulomb coefficients (the filling's target for friction).
    progress : callable, optional
        Called with a line per step.

    Examples
    --------
    On a noise-free log of the nominal robot (about 1.5 s, most of it the consistent estimate):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.identify import identify
    >>> ident = identify(geom, log, progress=lambda line: None)
    >>> list(ident.timings), ident.held_out.t.size
    (['prepare', 'regressor', 'least squares', 'consistent'], 73)
    """
    say = progress or (lambda _line: None)
    timings: dict[str, float] = {}
    clock = time.perf_counter()

    def step(name: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[name] = now - clock
        clock = now

    say(f"filtering and differentiating {log.t.size} samples, forward kinematics ...")
    samples = prepare(geom, log, filter_options)
    if validation_log is None:
        cut = samples.t[0] + 0.75 * (samples.t[-1] - samples.t[0])
        fit, held_out = samples.select(samples.t < cut), samples.select(samples.t >= cut)
    else:
        fit, held_out = samples, prepare(geom, validation_log, filter_options)
    step("prepare")
    say(f"regressor at {fit.t.size} + {held_out.t.size} samples ...")
    Y = regressor_function(geom)
    W, W_val = stacked_regressor(Y, fit), stacked_regressor(Y, held_out)
    W_b, W_b_val = base_regressor(W), base_regressor(W_val)
    K = base_map(geom)
    nominal = standard_parameters(geom, (nominal_friction[0],) * 3, (nominal_friction[1],) * 3)
    step("regressor")
    mask = rows_in_motion(fit)
    say("least squares (OLS, WLS) ...")
    estimates = {"OLS": ols(W_b, fit.tau, mask), "WLS": wls(W_b, fit.tau, mask)}
    step("least squares")
    say("physically consistent estimates (cvxpy + Clarabel: free, then with centres of mass on the axes) ...")
    sigma = estimates["WLS"].sigma
    estimates["consistent"] = consistent(W, fit.tau, K, nominal, sigma, mask)
    estimates["robot"] = consistent(W, fit.tau, K, nominal, sigma, mask, axis_com=True)
    feasible = is_feasible(estimates["OLS"].beta, K)
    step("consistent")
    predicted = {name: W_b_val @ e.beta for name, e in estimates.items()}
    validation = {name: validation_errors(W_b_val, held_out.tau, e.beta) for name, e in estimates.items()}
    standard = estimates["robot"].standard
    if standard is None:
        raise ValueError(f"the physically consistent estimate failed: {estimates['robot'].status}")
    robot = robot_geometry(geom, standard)
    friction = {"viscous": [float(v) for v in standard[28:31]], "coulomb": [float(v) for v in standard[31:34]]}
    return Identification(geom, estimates, feasible, validation, held_out, predicted, robot, friction, timings)


def _figure(ident: Identification, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    s = ident.held_out
    fig = Figure(figsize=(11, 7), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 2, sharex=True, gridspec_kw={"width_ratios": [2.2, 1.0]})
    for j in range(3):
        ax, res = axes[j]
        ax.plot(s.t, s.tau[:, j], color="0.2", linewidth=1.2, label="measured (filtered)")
        for name, color in (("WLS", "C0"), ("robot", "C3")):
            ax.plot(s.t, ident.predicted[name][:, j], "--", color=color, linewidth=1.0,
                    label=f"{name}: {100 * ident.validation[name][j]:.2f} % RMS error")
            res.plot(s.t, ident.predicted[name][:, j] - s.tau[:, j], color=color, linewidth=0.8)
        ax.set_ylabel(f"τ{j + 1} (N m)")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(True, linewidth=0.3)
        res.set_ylabel("predicted − measured (N m)")
        res.grid(True, linewidth=0.3)
    axes[-1][0].set_xlabel("t (s), held-out data")
    axes[-1][1].set_xlabel("t (s)")
    fig.suptitle(f"{ident.geom.name}: measured and predicted joint torques on held-out data")
    fig.savefig(path, dpi=120)
    return path


def _markdown(ident: Identification, truth: np.ndarray | None) -> str:
    e_ols, e_wls, e_c, e_r = (ident.estimates[k] for k in ("OLS", "WLS", "consistent", "robot"))
    well = ident.well_excited()
    head = "| base parameter | OLS | WLS ± std | consistent | robot file |" + (" true | WLS error |" if truth is not None
                                                                            else "")
    lines = [head, "|---|---|---|---|---|" + ("---|---|" if truth is not None else "")]
    for k, name in enumerate(BASE_NAMES):
        row = (f"| {name}{'' if well[k] else ' (weak)'} | {e_ols.beta[k]:.6g} | {e_wls.beta[k]:.6g} ± "
               f"{e_wls.std[k]:.2g} | {e_c.beta[k]:.6g} | {e_r.beta[k]:.6g} |")
        if truth is not None:
            rel = (e_wls.beta[k] - truth[k]) / abs(truth[k]) if truth[k] != 0 else float("nan")
            row += f" {truth[k]:.6g} | " + (f"{100 * rel:+.2f} % |" if truth[k] != 0
                                            else f"{e_wls.beta[k] - truth[k]:+.2g} (abs) |")
        lines.append(row)
    val = ["| estimate | held-out RMS torque error per joint |", "|---|---|"]
    val += [f"| {name} | " + ", ".join(f"{100 * v:.2f} %" for v in errs) + " |" for name, errs in ident.validation.items()]
    eig = ["| body | pseudo-inertia eigenvalues (consistent estimate) |", "|---|---|"]
    for b, body in enumerate(("active 1", "active 2", "active 3", "passive 1", "passive 2", "passive 3", "platform")):
        values = np.linalg.eigvalsh(pseudo_inertia(e_c.standard[4 * b:4 * b + 4])) if e_c.standard is not None else []
        eig.append(f"| {body} | " + ", ".join(f"{v:.4g}" for v in values) + " |")
    return "\n".join([
        f"# Identification of `{ident.geom.name}`", "",
        f"{ident.held_out.t.size} held-out samples; a parameter marked (weak) has a WLS relative standard "
        f"deviation above {100 * WELL_EXCITED:g} %.", "", *lines, "",
        f"OLS estimate physically consistent: **{ident.ols_feasible[0]}** (SDP status {ident.ols_feasible[1]}).", "",
        *val, "", *eig, "",
        "Friction of the robot estimate: viscous " + ", ".join(f"{v:.5g}" for v in ident.friction["viscous"])
        + " N m s/rad, Coulomb " + ", ".join(f"{v:.4g}" for v in ident.friction["coulomb"]) + " N m.", "",
        "Timings: " + ", ".join(f"{k} {v:.2f} s" for k, v in ident.timings.items()) + ".", ""])


def write_report(ident: Identification, folder: Path, truth: np.ndarray | None = None) -> list[Path]:
    """Write ``identified.toml`` (the robot file), ``identification.json``, ``identification.md`` and
    ``validation.png`` into ``folder``; ``truth`` (19,) adds the true base parameters to the tables.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from pathlib import Path
    >>> from ansmc.identify import identify, write_report
    >>> [p.name for p in write_report(identify(geom, log), Path("identified"))]
    ['identified.toml', 'identification.json', 'identification.md', 'validation.png']
    """
    folder.mkdir(parents=True, exist_ok=True)
    robot = folder / "identified.toml"
    robot.write_text("# Identified by `ansmc identify`: per-leg mass data in [legs]; use it with "
                     "`ansmc generate` and as the controllers' model.\n" + ident.robot.to_toml())
    data = {
        "geometry": ident.geom.name, "base_names": list(BASE_NAMES), "standard_names": list(PARAMETER_NAMES),
        "estimates": {name: {"beta": e.beta.tolist(), "std": e.std.tolist(), "sigma": e.sigma.tolist(),
                             "standard": None if e.standard is None else e.standard.tolist(), "status": e.status}
                      for name, e in ident.estimates.items()},
        "well_excited": [n for n, w in zip(BASE_NAMES, ident.well_excited()) if w],
        "ols_physically_consistent": ident.ols_feasible[0], "ols_feasibility_status": ident.ols_feasible[1],
        "validation_relative_rms": {k: v.tolist() for k, v in ident.validation.items()},
        "friction": ident.friction, "timings_s": ident.timings,
        **({"true_base": truth.tolist()} if truth is not None else {}),
    }
    written = [robot, folder / "identification.json", folder / "identification.md", folder / "validation.png"]
    write_json(written[1], data)
    written[2].write_text(_markdown(ident, truth))
    _figure(ident, written[3])
    return written
