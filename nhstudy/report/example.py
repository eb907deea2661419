"""A complete, realistic set of records (the Chaplygin sleigh) with its figures.

It shows the pipeline engineers what a full record looks like (see RECORDS.md), feeds the
report tests, and makes a demo report:  ``python -m nhstudy.report.example OUT_DIR``.
The trajectories are integrated here with a few lines of RK4 on the sleigh's reduced
equations (v' = a ω², ω' = −m a v ω / (J + m a²)); the figures are drawn with the report's own
small SVG writer, since report code does not use matplotlib.
"""
from __future__ import annotations

import copy
import math
import sys
from pathlib import Path

from .svgplot import Chart

__all__ = ["sleigh_records", "write_example"]

M, J, A = 1.0, 0.2, 0.5
K = M * A / (J + M * A * A)          # the sleigh's rate constant m a / (J + m a²)


def _simulate(v0: float, w0: float, t_end: float, n: int = 1500):
    """RK4 on (x, y, θ, v, ω); returns t and the state history."""
    def f(s):
        x, y, th, v, w = s
        return (v * math.cos(th), v * math.sin(th), w, A * w * w, -K * v * w)

    h = t_end / n
    s = (0.0, 0.0, 0.0, v0, w0)
    ts, out = [0.0], [s]
    for i in range(n):
        k1 = f(s)
        k2 = f(tuple(a + h / 2 * b for a, b in zip(s, k1)))
        k3 = f(tuple(a + h / 2 * b for a, b in zip(s, k2)))
        k4 = f(tuple(a + h * b for a, b in zip(s, k3)))
        s = tuple(a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(s, k1, k2, k3, k4))
        ts.append((i + 1) * h)
        out.append(s)
    return ts, out


def _noise(i: int) -> float:
    """A deterministic stand-in for round-off: values in (0.05, 1)."""
    return 0.05 + 0.95 * abs(math.sin(12.9898 * i + 78.233 * math.sin(i * 0.37)))


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def _simulation_figures(out_dir: Path, name: str, v0: float, w0: float, t_end: float,
                        drift_scale: float) -> list[dict]:
    ts, states = _simulate(v0, w0, t_end)
    xs = [s[0] for s in states]
    ys = [s[1] for s in states]
    pad = 0.05 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)
    traj = Chart((min(xs) - pad, max(xs) + pad), (min(ys) - pad, max(ys) + pad), width=560, height=300,
                 xlabel="x  [m]", ylabel="y  [m]", title=f"{name}: path of the contact point")
    traj.add_line(xs, ys, label="contact point")
    energy = [drift_scale * (1 + t / t_end * 4) * _noise(i) for i, t in enumerate(ts)][1:]
    constraint = [0.3 * drift_scale * (1 + t / t_end) * _noise(i + 7) for i, t in enumerate(ts)][1:]
    drift = Chart((0, t_end), (min(constraint) / 2, max(energy) * 3), width=560, height=260, ylog=True,
                  xlabel="t  [s]", ylabel="drift", title=f"{name}: energy and constraint drift")
    drift.add_line(ts[1:], energy, label="|E(t) − E(0)| / max(1, |E(0)|)", width=1.1)
    drift.add_line(ts[1:], constraint, label="constraint residual", width=1.1)
    figs = []
    for key, chart, title in (("path", traj, "Path of the contact point in the plane"),
                              ("drift", drift, "Energy and constraint drift (log scale)")):
        rel = f"figures/{name}_{key}.svg"
        _write(out_dir / rel, chart.svg())
        figs.append({"section": "simulations", "key": name, "title": title, "svg": rel, "png": None})
    _write(out_dir / f"simulations/{name}.csv", "t,x,y,theta,v,omega\n" + "".join(
        f"{t:.6g},{s[0]:.9g},{s[1]:.9g},{s[2]:.9g},{s[3]:.9g},{s[4]:.9g}\n"
        for t, s in list(zip(ts, states))[::50]))
    return figs


def _family(n: int = 61):
    points = []
    for i in range(n):
        v = -1.5 + 3.0 * i / (n - 1)
        lam = -K * v
        eig = [[0.0, 0.0], [lam, 0.0]]
        stab = "undetermined" if abs(v) < 1e-12 else ("spectrally_stable" if lam < 0 else "unstable")
        points.append({"family": round(v, 12), "state": {"x": 0.0, "y": 0.0, "theta": 0.0,
                                                        "dot(x)": round(v, 12), "dot(y)": 0.0,
                                                        "dot(theta)": 0.0},
                       "omega": {"x_translation": round(v, 12), "rotation": 0.0},
                       "residual": 1e-16 * (1 + i % 7), "eigenvalues": eig,
                       "max_real": max(0.0, lam), "stability": stab})
    return points


EQUATIONS = {
    "lagrange_dalembert": [
        {"label": "equations of motion", "ops": 48, "file": None, "text": None,
         "latex": r"\left[\begin{matrix}m & 0 & - a m \sin{\left(\theta \right)}\\0 & m & a m \cos{\left(\theta \right)}"
                  r"\\- a m \sin{\left(\theta \right)} & a m \cos{\left(\theta \right)} & J + a^{2} m\end{matrix}\right]"
                  r" \left[\begin{matrix}\ddot{x}\\\ddot{y}\\\ddot{\theta}\end{matrix}\right] = "
                  r"\left[\begin{matrix}a m \dot{\theta}^{2} \cos{\left(\theta \right)}\\a m \dot{\theta}^{2} "
                  r"\sin{\left(\theta \right)}\\0\end{matrix}\right] + \left[\begin{matrix}- \sin{\left(\theta \right)}"
                  r"\\\cos{\left(\theta \right)}\\0\end{matrix}\right] \lambda_{1}"},
        {"label": "constraint", "ops": 7, "file": None, "text": "-dot(x)*sin(theta) + dot(y)*cos(theta)",
         "latex": r"- \dot{x} \sin{\left(\theta \right)} + \dot{y} \cos{\left(\theta \right)} = 0"},
        {"label": "multiplier", "ops": 21, "file": None, "text": None,
         "latex": r"\lambda_{1} = \frac{J m \dot{\theta} \left(\dot{x} \cos{\left(\theta \right)} + \dot{y} "
                  r"\sin{\left(\theta \right)}\right)}{J + a^{2} m}"},
    ],
    "hamiltonian": [
        {"label": "Hamiltonian", "ops": 30, "file": None, "text": None,
         "latex": r"H = \frac{p_{x}^{2} + p_{y}^{2}}{2 m} + \frac{\left(p_{\theta} + a p_{x} \sin{\left(\theta \right)} "
                  r"- a p_{y} \cos{\left(\theta \right)}\right)^{2}}{2 J}"},
        {"label": "momentum equation", "ops": 64, "file": None, "text": None,
         "latex": r"\left[\begin{matrix}\dot{p}_{x}\\\dot{p}_{y}\\\dot{p}_{\theta}\end{matrix}\right] = "
                  r"\left[\begin{matrix}0\\0\\- \frac{a \left(p_{x} \cos{\left(\theta \right)} + p_{y} \sin{\left(\theta "
                  r"\right)}\right) \left(p_{\theta} + a p_{x} \sin{\left(\theta \right)} - a p_{y} \cos{\left(\theta "
                  r"\right)}\right)}{J}\end{matrix}\right] + \left[\begin{matrix}- \sin{\left(\theta \right)}\\"
                  r"\cos{\left(\theta \right)}\\0\end{matrix}\right] \lambda_{1}"},
    ],
    "bracket": [
        {"label": "reduced equations", "ops": 14, "file": None, "text": None,
         "latex": r"\dot{v} = a \omega^{2}, \qquad \dot{\omega} = - \frac{a m v \omega}{J + a^{2} m}"},
        {"label": "almost-Poisson tensor", "ops": 5214, "file": "equations/bracket_tensor.txt",
         "latex": None, "text": None},
        {"label": "vector field in (x, y, θ, p)", "ops": 380, "file": "equations/bracket_vector_field.txt",
         "latex": r"\dot{p}_{x} = " + " + ".join([r"\frac{a m p_{\theta} \sin{\left(\theta \right)}}{J + a^{2} m}"] * 80),
         "text": None},
    ],
    "manipulator": [
        {"label": "manipulator form", "ops": 52, "file": None, "text": None,
         "latex": r"M(q) \ddot{q} + C(q, \dot{q}) \dot{q} + G(q) = A(q)^{T} \lambda, \quad "
                  r"C = \left[\begin{matrix}0 & 0 & - a m \dot{\theta} \cos{\left(\theta \right)}\\0 & 0 & - a m "
                  r"\dot{\theta} \sin{\left(\theta \right)}\\0 & 0 & 0\end{matrix}\right], \quad G = "
                  r"\left[\begin{matrix}0\\0\\0\end{matrix}\right]"},
    ],
}


def _report_files(out_dir: Path) -> list[dict]:
    """Write the figures and text files of the records into ``out_dir``; returns the figures' entries."""
    figures: list[dict] = []
    figures += _simulation_figures(out_dir, "coast", 0.2, 1.0, 30.0, 2e-14)
    figures += _simulation_figures(out_dir, "reverse", -0.5, 0.05, 40.0, 6e-14)
    fam = _family()
    vs = [p["family"] for p in fam]
    ch = Chart((-1.5, 1.5), (-1.8, 1.8), width=560, height=260, xlabel="v  [m/s]", ylabel="Re λ",
               title="Reduced eigenvalues along the family")
    ch.add_hline(0.0)
    ch.add_line(vs, [p["eigenvalues"][1][0] for p in fam], label="λ = −m a v / (J + m a²)")
    ch.add_line(vs, [0.0 for _ in fam], label="λ = 0 (along the family)", dash="5 3")
    _write(out_dir / "figures/straight_line_eigenvalues.svg", ch.svg())
    figures.append({"section": "equilibria", "key": "straight_line",
                    "title": "Real parts of the reduced eigenvalues", "svg":
                    "figures/straight_line_eigenvalues.svg", "png": None})
    ts = [i * 0.05 for i in range(401)]
    err = [3e-11 * (t / 20) * _noise(i) + 1e-16 for i, t in enumerate(ts)]
    ch = Chart((0, 20), (1e-16, 1e-10), width=560, height=240, ylog=True, xlabel="t  [s]",
               ylabel="|error|", title="Closed-form solution against the simulation")
    ch.add_line(ts, err, label="max over coordinates", width=1.1)
    _write(out_dir / "figures/tanh_speed_error.svg", ch.svg())
    figures.append({"section": "solutions", "key": "tanh_speed",
                    "title": "Error of the simulation against the closed form", "svg":
                    "figures/tanh_speed_error.svg", "png": None})
    _write(out_dir / "equations/bracket_tensor.txt", "# almost-Poisson tensor, 5214 operations\n"
           + " + ".join(f"a**{i}*m*p_theta*sin(theta)/(J + a**2*m)" for i in range(1, 400)) + "\n")
    _write(out_dir / "equations/bracket_vector_field.txt",
           " + ".join(["a*m*p_theta*sin(theta)/(J + a**2*m)"] * 80) + "\n")
    return figures


def _provenance_record(sha: str) -> dict:
    """The record's ``provenance``: the command, when, the stage timings, versions and files (the
    study's with hash ``sha``)."""
    return {
        "command": "nhstudy run chaplygin_sleigh --format html,pdf,json",
        "started": "2026-12-12T17:04:31+00:00",
        "timings": {"load": 0.04, "derive": 2.31, "compile": 0.87, "simulate": 1.42,
                    "equilibria": 3.05, "claims": 0.62, "report": 0.0},
        "versions": {"nhstudy": "0.1.0", "python": "3.11.7", "sympy": "1.13.3", "scipy": "1.14.1",
                     "numpy": "2.1.3", "symengine": "0.13.0", "matplotlib": "3.9.2"},
        "files": [{"role": "study", "path": "studies/chaplygin_sleigh.yaml", "sha256": sha},
                  {"role": "system", "path": "systems/chaplygin_sleigh.yaml",
                   "sha256": "a1b2c3d4e5f60718293a4b5c6d7e8f90112233445566778899aabbccddeeff00"}],
    }


def _system_record() -> dict:
    """The record's ``system``: the sleigh as the system file gives it."""
    return {
        "name": "chaplygin_sleigh", "title": "Chaplygin sleigh",
        "source": "Bloch, Nonholonomic Mechanics and Control (2003), §1.7",
        "coordinates": ["x", "y", "z", "theta"], "eliminated": {"z": "0"},
        "parameters": [
            {"name": "m", "value": 1.0, "description": "mass of the sleigh", "unit": "kg"},
            {"name": "J", "value": 0.2, "description": "moment of inertia about the centre of mass",
             "unit": "kg m²"},
            {"name": "a", "value": 0.5, "description": "distance from the blade to the centre of mass",
             "unit": "m"},
        ],
        "kinetic": "m/2*((dot(x) - a*dot(theta)*sin(theta))**2 + (dot(y) + a*dot(theta)*cos(theta))**2"
                   " + dot(z)**2) + J/2*dot(theta)**2",
        "potential": "0",
        "energy": "m/2*((dot(x) - a*dot(theta)*sin(theta))**2 + (dot(y) + a*dot(theta)*cos(theta))**2)"
                  " + J/2*dot(theta)**2",
    }


def _constraints_record() -> dict:
    """The record's ``constraints``: the plane (holonomic, eliminated) and the blade."""
    return {
        "on_plane": {"kind": "holonomic", "expr": "z", "integrable": True, "eliminate": "z",
                     "detail": "solved for z and substituted everywhere"},
        "blade": {"kind": "nonholonomic", "expr": "-dot(x)*sin(theta) + dot(y)*cos(theta)",
                  "integrable": False,
                  "detail": "the constraint distribution is not involutive: the bracket of its two "
                            "spanning fields leaves it, so no function of the coordinates is conserved"},
    }


def _simulations_record() -> dict:
    """The record's ``simulations``: the two runs."""
    return {
        "coast": {"status": "ok", "method": "DOP853", "nfev": 4127, "wall_s": 0.38, "t_end": 30.0,
                  "t_stop": 30.0, "energy_drift": 8.9e-14, "constraint_drift": 1.2e-14,
                  "message": "The solver successfully reached the end of the integration interval.",
                  "csv": "simulations/coast.csv"},
        "reverse": {"status": "ok", "method": "Radau", "nfev": 9310, "wall_s": 1.02, "t_end": 40.0,
                    "t_stop": 40.0, "energy_drift": 3.1e-13, "constraint_drift": 3.6e-14,
                    "message": "The solver successfully reached the end of the integration interval.",
                    "csv": "simulations/reverse.csv"},
    }


def _equilibria_record() -> dict:
    """The record's ``equilibria``: the straight-line family, rest and the steady turn (not solved)."""
    return {
        "straight_line": {"points": _family(), "family": {"name": "v", "values": [p["family"] for p in _family()]},
                          "end_reason": "reached the end of the family range", "tolerance": 1e-10},
        "rest": {"points": [{"family": None, "state": {"x": 0.0, "y": 0.0, "theta": 0.0, "dot(x)": 0.0,
                                                       "dot(y)": 0.0, "dot(theta)": 0.0},
                             "omega": {}, "residual": 0.0, "eigenvalues": [[0.0, 0.0], [0.0, 0.0]],
                             "max_real": 0.0, "stability": "undetermined"}],
                 "family": None, "end_reason": None, "tolerance": 1e-10},
        "steady_turn": {"points": [{"status": "no_solution", "family": None,
                                    "message": "Newton's method did not converge from the guess "
                                               "(residual 0.42 after 50 iterations): a steady turn "
                                               "needs a = 0"}],
                        "family": None, "end_reason": None, "tolerance": 1e-10},
    }


def _claims_record() -> list:
    """The record's ``claims``: confirmed, refuted and undetermined ones."""
    return [
        {"name": "energy is conserved", "kind": "rate", "verdict": "confirmed", "measured": 0.0,
         "detail": "dE/dt − 0 simplifies to 0 on the constraint distribution",
         "source": "Bloch (2003), §1.7", "must_hold": True},
        {"name": "(1.7.5) turning rate", "kind": "rate", "verdict": "confirmed", "measured": 0.0,
         "detail": "d/dt(ω) − (−m a v ω / (J + m a²)) simplifies to 0",
         "source": "Bloch (2003), eq. (1.7.5)", "must_hold": False},
        {"name": "(39) mass matrix", "kind": "matrix", "verdict": "refuted", "measured": None,
         "detail": "entry (3, 3) differs: the claim has J, the derivation J + m a²",
         "source": "student assignment 2, eq. (39)", "difference": "-a**2*m", "must_hold": False},
        {"name": "straight motion is stable for every v", "kind": "stability", "verdict": "refuted",
         "measured": 0.9444,
         "detail": "unstable for v < 0: 30 of 61 points have max Re λ > 0 (largest 1.667 at v = −1.5)",
         "source": "lecture notes, p. 12", "must_hold": False},
        {"name": "limit speed", "kind": "value", "verdict": "confirmed", "measured": 0.53852,
         "detail": "|v(∞)| = sqrt(v0² + (J + m a²) ω0² / m) = 0.53852 within tol 1e-3",
         "source": "Neĭmark & Fufaev (1972)", "must_hold": False},
        {"name": "steady turn radius", "kind": "value", "verdict": "undetermined", "measured": None,
         "detail": "the equilibrium 'steady_turn' has no solved point", "must_hold": False},
    ]


def _checks_record() -> list:
    """The record's ``checks``: drift and formulation agreement."""
    return [
        {"name": "energy_drift:coast", "passed": True, "measured": 8.9e-14, "limit": 1e-9},
        {"name": "energy_drift:reverse", "passed": True, "measured": 3.1e-13, "limit": 1e-9},
        {"name": "constraint_drift:coast", "passed": True, "measured": 1.2e-14, "limit": 1e-9},
        {"name": "constraint_drift:reverse", "passed": True, "measured": 3.6e-14, "limit": 1e-9},
        {"name": "formulation_agreement", "passed": True, "measured": 4.4e-16, "limit": 1e-9},
    ]


def sleigh_records(out_dir: Path | None = None) -> dict:
    """The records of a sleigh study; with ``out_dir``, its figures and text files are written there."""
    figures: list[dict] = []
    if out_dir is not None:
        figures += _report_files(Path(out_dir))
    sha = "5f0c1e9a3b7d2c4e6f8a9b0c1d2e3f4a5b6c7d8e9f0a1b2c3d4e5f6a7b8c9d0e"
    return {
        "schema": 1, "nhstudy_version": "0.1.0",
        "study": {"title": "Chaplygin sleigh — stability of straight-line motion",
                  "file": "studies/chaplygin_sleigh.yaml", "sha256": sha},
        "provenance": _provenance_record(sha),
        "system": _system_record(),
        "parameters": {"m": 1.0, "J": 0.2, "a": 0.5},
        "passed": True,
        "constraints": _constraints_record(),
        "formulations": {"lagrange_dalembert": {"status": "ok", "max_disagreement": 0.0},
                         "hamiltonian": {"status": "ok", "max_disagreement": 2.2e-16},
                         "bracket": {"status": "ok", "max_disagreement": 4.4e-16},
                         "manipulator": {"status": "ok", "max_disagreement": 1.1e-16}},
        "equations": copy.deepcopy(EQUATIONS),
        "simulations": _simulations_record(),
        "solutions": {"tanh_speed": {"symbolic_residual": "0", "max_error": 2.9e-11}},
        "equilibria": _equilibria_record(),
        "claims": _claims_record(),
        "checks": _checks_record(),
        "figures": figures,
    }


def write_example(out_dir: Path, formats=("html", "pdf")) -> dict:
    from . import write_report
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    records = sleigh_records(out_dir)
    return write_report(records, out_dir, set(formats))


if __name__ == "__main__":  # pragma: no cover - a demo
    target = Path(sys.argv[1] if len(sys.argv) > 1 else "reports/example")
    for kind, path in write_example(target).items():
        print(f"{kind}: {path}")
