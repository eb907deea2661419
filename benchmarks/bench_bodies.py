"""nhstudy against sympy.physics.mechanics KanesMethod on the body-form systems bundled with nhstudy.

    python benchmarks/bench_bodies.py [--systems rattleback chaplygin_ball whipple_bicycle]
                                      [--out benchmarks/BODIES.md] [--states 10] [--timeout 600]

For each system file (systems/<name>.yaml), in one run:
  * derive+compile, cold (NHSTUDY_NO_CACHE=1, a fresh process): nhstudy load_system, derive
    (Lagrange-d'Alembert) and compile, each timed;
  * the same model with KanesMethod (a fresh process): frames and points from nhstudy's own
    ``nhstudy.input.bodies.kinematics.Tree`` (the same kinematic description; built untimed), then, timed:
    point velocities, RigidBody objects, gravity, KanesMethod with u_i = q_i', the rolling rows as
    velocity constraints with dependent speeds, the bicycle's front-contact height as a
    configuration constraint (pitch dependent; its time derivative among the velocity constraints)
    and ``kanes_equations``; then, timed separately, ``mass_matrix_full`` and ``forcing_full`` with
    the parameter values substituted and lambdified (cse=True), as PyDy's lambdify backend would.
    A KanesMethod run that takes longer than --timeout seconds is stopped and reported as "> T s";
  * agreement: at random admissible states (random q; the bicycle's pitch solved from its
    configuration constraint; random independent speeds; the dependent speeds from the velocity
    constraints) nhstudy's ``problem.rhs`` and KanesMethod's MM_full \\ forcing_full agree to 1e-8
    (max |difference| / max(1, max |rhs|) per state), or the script exits 1;
  * rhs microseconds per evaluation (best of 5 timeit runs): ``problem.rhs`` against the lambdified
    MM_full, forcing_full and numpy.linalg.solve.

The rattleback's height z is eliminated on both sides, as its system file says (eliminate: z):
z = model.holonomic[0].solution, substituted (with its rate) into the mass centre's velocity.

Each side runs in its own spawned process, one after the other, so that neither inherits the
other's sympy caches and a runaway KanesMethod can be stopped. Times are wall clock on this
machine: read the ratios measured in one run, not the absolute numbers.
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import platform
import queue
import signal
import sys
import time
import traceback
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

from timing import rhs_microseconds  # noqa: E402

os.environ["NHSTUDY_NO_CACHE"] = "1"     # inherited by the spawned processes: nothing from the disk cache

SYSTEMS = ("rolling_coin_bodies", "rattleback", "chaplygin_ball", "whipple_bicycle")

# KanesMethod's choices per system: dependent speeds (their block of the velocity constraints must be
# invertible: the translational rates, plus for the bicycle the yaw, pitch and front-wheel rates, the
# usual choice with roll, steer and rear-wheel rates independent) and the dependent coordinate of a
# configuration constraint that is kept (the bicycle's pitch).
# The order of the velocity constraints and of the dependent speeds matters to KanesMethod: it solves
# for the dependent speeds by sympy's symbolic LU, which takes the first pivot it cannot prove zero.
# With the bicycle's rows in the file's order (rear x, y, front x, y, then the height's rate) and the
# speeds x, y, yaw, pitch, front, its fourth pivot (front y row, pitch column) vanishes identically:
# after the rear rows are eliminated, the front rows' yaw and pitch columns are parallel (both rates
# move the front contact across the line from the rear contact), and the lambdified equations divide
# by zero at every state (NaN). Rear rows, the height's rate (for the pitch rate), then the front rows
# gives pivots that are nonzero in general.
CHOICES = {
    "rolling_coin_bodies": dict(dependent_speeds=("x", "y"), dependent_coordinates=(), rows=None),
    "rattleback": dict(dependent_speeds=("x", "y"), dependent_coordinates=(), rows=None),
    "chaplygin_ball": dict(dependent_speeds=("x", "y"), dependent_coordinates=(), rows=None),
    "whipple_bicycle": dict(dependent_speeds=("x", "y", "pitch", "yaw", "front"),
                            dependent_coordinates=("pitch",),
                            rows=("rear_contact_x", "rear_contact_y", "front_contact_height",
                                  "front_contact_x", "front_contact_y")),
}

# ranges of the random states: coordinate -> (low, high); unlisted coordinates U(-1, 1)
Q_RANGES = {
    "rolling_coin_bodies": {"x": (-1, 1), "y": (-1, 1), "theta": (-1, 1), "psi": (-3, 3), "phi": (-3, 3)},
    "rattleback": {"x": (-1, 1), "y": (-1, 1), "gamma": (-3, 3), "alpha": (-0.4, 0.4), "beta": (-0.4, 0.4)},
    "chaplygin_ball": {"x": (-1, 1), "y": (-1, 1), "psi": (-3, 3), "theta": (-1, 1), "phi": (-3, 3)},
    "whipple_bicycle": {"x": (-1, 1), "y": (-1, 1), "yaw": (-3, 3), "roll": (-0.4, 0.4), "steer": (-0.4, 0.4),
                        "rear": (-3, 3), "front": (-3, 3)},
}
U_RANGES = {
    "rolling_coin_bodies": {"theta": (-1, 1), "psi": (-2, 2), "phi": (-5, 5)},
    "rattleback": {"gamma": (-3, 3), "alpha": (-2, 2), "beta": (-2, 2)},
    "chaplygin_ball": {"psi": (-2, 2), "theta": (-2, 2), "phi": (-2, 2)},
    "whipple_bicycle": {"roll": (-1, 1), "steer": (-1, 1), "rear": (-15, 15)},
}


def system_path(name) -> Path:
    return ROOT / "systems" / f"{name}.yaml"



# -- the model in plain symbols (shared by both sides, untimed) --------------------------------------
def reduced(model):
    """(remaining coordinates, {eliminated name: solution}, kept holonomic constraints) of ``model``."""
    elim = {h.eliminate: h.solution for h in model.holonomic if h.eliminate}
    kept = [h for h in model.holonomic if not h.eliminate]
    coords = [c for c in model.coordinates if c not in elim]
    return coords, elim, kept


def plain_elimination(model):
    """{z: solution, dot(z): its time derivative} in nhstudy's plain symbols (q' = dot(q))."""
    import sympy as sp
    from nhstudy.input.expr import sym, vel
    coords, elim, _ = reduced(model)
    subs = {}
    for name, sol in elim.items():
        sol = sp.sympify(sol)
        subs[sym(name)] = sol
        subs[vel(name)] = sum((sp.diff(sol, sym(c)) * vel(c) for c in coords), sp.Integer(0))
    return subs


def plain_rate(expr, coords):
    """d/dt of an expression of the coordinates (no explicit t), with q' = dot(q)."""
    import sympy as sp
    from nhstudy.input.expr import sym, vel
    return sum((sp.diff(expr, sym(c)) * vel(c) for c in coords), sp.Integer(0))


# -- admissible random states (untimed; in the parent) ----------------------------------------------
def random_states(name, model, count, rng):
    """``count`` admissible states as (q, u) dicts by coordinate name: random coordinates, the
    dependent coordinate solved from the configuration constraint (scipy), random independent speeds
    and the dependent speeds from the velocity constraints (linear in the speeds)."""
    import sympy as sp
    from scipy.optimize import brentq
    from nhstudy.input.expr import sym, vel
    coords, _, kept = reduced(model)
    choice = CHOICES[name]
    values = {sym(k): sp.Float(v) for k, v in model.parameter_values.items()}
    esubs = plain_elimination(model)
    qs = [sym(c) for c in coords]
    us = [vel(c) for c in coords]
    rows = [sp.sympify(r.expr).xreplace(esubs) for r in model.nonholonomic]
    phis = [sp.sympify(h.expr).xreplace(esubs) for h in kept]
    rows += [plain_rate(p, coords) for p in phis]
    A = sp.Matrix([[sp.diff(r, u) for u in us] for r in rows]).xreplace(values)
    b = sp.Matrix([r.xreplace({u: 0 for u in us}) for r in rows]).xreplace(values)
    A_f = sp.lambdify([qs], A, "numpy")
    b_f = sp.lambdify([qs], b, "numpy")
    phi_f = [sp.lambdify([qs], p.xreplace(values), "numpy") for p in phis]
    dep_q = list(choice["dependent_coordinates"])
    dep_u = [coords.index(c) for c in choice["dependent_speeds"]]
    ind_u = [i for i in range(len(coords)) if i not in dep_u]
    out = []
    while len(out) < count:
        q = np.array([rng.uniform(*Q_RANGES[name].get(c, (-1, 1))) for c in coords])
        if dep_q:
            (k,) = [coords.index(c) for c in dep_q]   # one kept constraint, one dependent coordinate here
            (f,) = phi_f

            def g(v):
                qq = q.copy()
                qq[k] = v
                return float(f(qq))
            try:
                q[k] = brentq(g, -0.3, 0.3, xtol=1e-15, rtol=1e-15, maxiter=200)
            except ValueError:
                continue      # no sign change in the bracket: draw again
        u = np.zeros(len(coords))
        for i in ind_u:
            u[i] = rng.uniform(*U_RANGES[name].get(coords[i], (-1, 1)))
        Aq = np.array(A_f(q), dtype=float)
        bq = np.array(b_f(q), dtype=float).ravel()
        # A[:, dep] u_dep = -(A[:, ind] u_ind + b)
        u[dep_u] = np.linalg.solve(Aq[:, dep_u], -(Aq[:, ind_u] @ u[ind_u] + bq))
        resid = Aq @ u + bq
        assert np.abs(resid).max() < 1e-10 * max(1.0, np.abs(u).max()), resid
        for f in phi_f:
            assert abs(float(f(q))) < 1e-12
        out.append((dict(zip(coords, q.tolist())), dict(zip(coords, u.tolist()))))
    return out


# -- nhstudy side (a spawned process) ---------------------------------------------------------------
def _preimport():
    """The libraries either side may import lazily, imported before any timing (warm imports, cold caches)."""
    import scipy.linalg  # noqa: F401
    import scipy.optimize  # noqa: F401
    import symengine  # noqa: F401
    import sympy.physics.mechanics  # noqa: F401
    import nhstudy
    # the nhstudy next to this script (sys.path above), not another installed copy
    assert Path(nhstudy.__file__).resolve().is_relative_to(ROOT), nhstudy.__file__


def nhstudy_side(name, states, result):
    try:
        _preimport()
        import nhstudy
        path = system_path(name)
        t0 = time.perf_counter()
        model = nhstudy.load_system(path)
        t1 = time.perf_counter()
        eqs = nhstudy.derive(model, ["lagrange_dalembert"]).primary
        t2 = time.perf_counter()
        row = dict(load=t1 - t0, derive=t2 - t1)
        try:
            problem = nhstudy.compile(eqs)
        except Exception as exc:      # reported, not hidden: the table says the compile failed
            row.update(compile_error=f"{type(exc).__name__}: {exc}"[:4000])
            result.put(row)
            return
        t3 = time.perf_counter()
        row.update(compile=t3 - t2, backend=problem._core.backend)
        names = list(problem.state_names)
        n = len(names) // 2
        coords = names[:n]
        assert names[n:] == [f"dot({c})" for c in coords], names
        rhs = []
        for q, u in states:
            x = np.array([q[c] for c in coords] + [u[c] for c in coords])
            rhs.append(dict(zip(names, np.asarray(problem.rhs(0.0, x), dtype=float).tolist())))
        q, u = states[0]
        x = np.array([q[c] for c in coords] + [u[c] for c in coords])
        row.update(rhs=rhs, us=rhs_microseconds(lambda: problem.rhs(0.0, x)), state_names=names)
        from nhstudy.numeric.native import native_unavailable
        if native_unavailable() is None:          # the same equations with backend c
            t4 = time.perf_counter()
            native = nhstudy.compile(eqs, backend="c")
            row.update(c_build=time.perf_counter() - t4, us_c=rhs_microseconds(lambda: native.rhs(0.0, x)))
            row["rhs_c"] = [dict(zip(names, native.rhs(0.0, np.array([q[c] for c in coords] + [u[c] for c in coords]))
                                     .tolist())) for q, u in states]
        result.put(row)
    except Exception:
        result.put(dict(error=traceback.format_exc()))


# -- KanesMethod side (a spawned process) -----------------------------------------------------------
class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def kane_model(name, model, tree):
    """KanesMethod of ``model`` on ``tree`` (frames and points): returns (kane, q, u by name)."""
    import sympy as sp
    import sympy.physics.mechanics as me
    from nhstudy.input.expr import sym, vel
    coords, elim, kept = reduced(model)
    choice = CHOICES[name]
    spec = model.body_spec
    if spec.loads or spec.particles:
        raise NotImplementedError("loads and particles are not in the three benchmark systems")
    t = tree.t
    N = tree.N
    qf = {c: tree.mech(sym(c)) for c in model.coordinates}
    uf = {c: me.dynamicsymbols(f"u_{c}") for c in coords}
    # plain -> mechanics, with dot(q) as the generalized speed u_q (velocity constraints)
    esubs = plain_elimination(model)
    to_u = {vel(c): uf[c] for c in coords}

    def speeds(expr):
        return tree.mech(sp.sympify(expr).xreplace(esubs).xreplace(to_u))

    # the eliminated coordinates in the mass centres' velocities (mechanics symbols)
    msubs = []
    for zname, sol in elim.items():
        zs = tree.mech(sol)
        msubs.append((qf[zname].diff(t), zs.diff(t)))
        msubs.append((qf[zname], zs))
    bodies, loads = [], []
    gvec = tree.vector(*spec.gravity) if spec.gravity is not None else None
    for b in spec.bodies:
        G = tree.points[b.mass_center]
        v = tree.velocity(b.mass_center)
        if msubs:
            v = v.subs(msubs)
        G.set_vel(N, v)
        F = tree.frames[b.frame]
        Fi = tree.frames[b.inertia_frame]
        axes = (Fi.x, Fi.y, Fi.z)
        I = sum((b.inertia[i][j] * (axes[i] | axes[j]) for i in range(3) for j in range(3)
                 if b.inertia[i][j] != 0), me.Dyadic(0))
        bodies.append(me.RigidBody(b.name, G, F, b.mass, (I, G)))
        if gvec is not None:
            loads.append((G, b.mass * gvec))
    dep_q = [c for c in coords if c in choice["dependent_coordinates"]]
    ind_q = [c for c in coords if c not in dep_q]
    dep_u = [c for c in coords if c in choice["dependent_speeds"]]
    ind_u = [c for c in coords if c not in dep_u]
    kd = [qf[c].diff(t) - uf[c] for c in ind_q + dep_q]
    config = [tree.mech(sp.sympify(h.expr).xreplace(esubs)) for h in kept]
    by_name = {r.name: speeds(r.expr) for r in model.nonholonomic}
    by_name.update({h.name: speeds(plain_rate(sp.sympify(h.expr).xreplace(esubs), coords)) for h in kept})
    order = choice["rows"] or list(by_name)
    assert sorted(order) == sorted(by_name), (order, list(by_name))
    vel_cons = [by_name[k] for k in order]
    kw = {}
    if dep_q:
        kw.update(q_dependent=[qf[c] for c in dep_q], configuration_constraints=config)
    if dep_u:
        kw.update(u_dependent=[uf[c] for c in dep_u], velocity_constraints=vel_cons)
    kane = me.KanesMethod(N, q_ind=[qf[c] for c in ind_q], u_ind=[uf[c] for c in ind_u], kd_eqs=kd, **kw)
    kane.kanes_equations(bodies, loads)
    q_names = ind_q + dep_q
    u_names = ind_u + dep_u
    return kane, q_names, u_names, qf, uf


def kane_side(name, states, timeout, result):
    try:
        _preimport()
        import sympy as sp
        import nhstudy
        from nhstudy.input.bodies.kinematics import Tree
        from nhstudy.input.expr import sym
        model = nhstudy.load_system(system_path(name))          # untimed: the model, not its equations
        t0 = time.perf_counter()
        tree = Tree(model.body_spec, model.coordinates)          # untimed: the shared kinematic description
        t1 = time.perf_counter()
        row = dict(tree=t1 - t0)
        signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(int(timeout))
        try:
            t1 = time.perf_counter()
            kane, q_names, u_names, qf, uf = kane_model(name, model, tree)
            MM, F = kane.mass_matrix_full, kane.forcing_full
            t2 = time.perf_counter()
            values = {sym(k): sp.Float(v) for k, v in model.parameter_values.items()}
            MMn, Fn = MM.xreplace(values), F.xreplace(values)
            q_args = [qf[c] for c in q_names]
            u_args = [uf[c] for c in u_names]
            f = sp.lambdify([q_args, u_args], [MMn, Fn], modules="numpy", cse=True)
            t3 = time.perf_counter()
        except _Timeout:
            row.update(timeout=timeout)
            result.put(row)
            return
        finally:
            signal.alarm(0)
        row.update(kane=t2 - t1, lam=t3 - t2)
        extra = (MMn.free_symbols | Fn.free_symbols) - {tree.t}
        if extra:
            raise ValueError(f"symbols left in KanesMethod's equations: {sorted(map(str, extra))}")

        def rhs(qv, uv):
            M, Fv = f(qv, uv)
            return np.linalg.solve(np.asarray(M, dtype=float), np.asarray(Fv, dtype=float).ravel())

        np.seterr(all="ignore")       # a division by zero shows as inf/NaN in the comparison (not as numpy
                                      # warnings that print the whole generated source line)

        names = [f"{c}" for c in q_names] + [f"dot({c})" for c in u_names]
        out = []
        for q, u in states:
            qv = np.array([q[c] for c in q_names])
            uv = np.array([u[c] for c in u_names])
            out.append(dict(zip(names, rhs(qv, uv).tolist())))
        q, u = states[0]
        qv = np.array([q[c] for c in q_names])
        uv = np.array([u[c] for c in u_names])
        row.update(rhs=out, us=rhs_microseconds(lambda: rhs(qv, uv)), ops_mm=int(sp.count_ops(MM)),
                   ops_f=int(sp.count_ops(F)))
        row.update(pydy_cython(MMn, Fn, q_args, u_args, qv, uv, timeout, rhs))
        result.put(row)
    except Exception:
        result.put(dict(error=traceback.format_exc()))


def pydy_cython(MMn, Fn, q_args, u_args, qv, uv, timeout, rhs):
    """PyDy's cython generator on the same full mass matrix and forcing (x = (q, u), M_full x' =
    F_full): its build time and rhs microseconds, checked against the lambdified rhs; {} if the
    cython backend cannot be built here, a timeout row if the build takes longer than timeout."""
    import tempfile
    try:
        from pydy.codegen.ode_function_generators import generate_ode_function
    except ImportError:
        return {}
    cwd = os.getcwd()
    os.chdir(tempfile.mkdtemp(prefix="nhstudy-pydy-"))     # PyDy writes its sources in the working directory
    signal.alarm(int(timeout))
    try:
        t0 = time.perf_counter()
        # one constant that appears nowhere: without constants PyDy passes a list where its cython
        # function wants an array
        import sympy as sp
        f = generate_ode_function(Fn, q_args, u_args, [sp.Symbol("_unused")], mass_matrix=MMn, generator="cython",
                                  constants_arg_type="array", specifieds_arg_type="array")
        build = time.perf_counter() - t0
    except _Timeout:
        return dict(cy_timeout=timeout)
    except Exception as exc:           # no compiler or Cython: said in the table, not hidden
        return dict(cy_error=f"{type(exc).__name__}: {exc}"[:300])
    finally:
        signal.alarm(0)
        os.chdir(cwd)
    x = np.concatenate((qv, uv))
    p = np.zeros(1)
    err = float(np.abs(f(x, 0.0, p) - rhs(qv, uv)).max() / max(1.0, np.abs(rhs(qv, uv)).max()))
    return dict(cy_build=build, us_cy=rhs_microseconds(lambda: f(x, 0.0, p)), cy_err=err)


def run_child(target, args, timeout):
    """Run ``target(*args, result_queue)`` in a spawned process; its result dict, or a timeout/crash row."""
    ctx = mp.get_context("spawn")
    result = ctx.Queue()
    p = ctx.Process(target=target, args=tuple(args) + (result,))
    p.start()
    try:
        row = result.get(timeout=timeout)
    except queue.Empty:
        row = dict(timeout=timeout, killed=True)
    p.join(30)
    if p.is_alive():
        p.kill()
        p.join()
    return row


# -- the comparison ---------------------------------------------------------------------------------
def compare(ours, theirs, coords):
    """max over states of max |ours - theirs| / max(1, max |ours|) over q' and u' of every coordinate."""
    worst = 0.0
    keys = list(coords) + [f"dot({c})" for c in coords]
    for a, b in zip(ours, theirs):
        va = np.array([a[k] for k in keys])
        vb = np.array([b[k] for k in keys])
        d = float(np.abs(va - vb).max() / max(1.0, np.abs(va).max()))
        if not np.isfinite(d):
            return float("nan")      # a non-finite rhs on either side: reported as nan, and a failure
        worst = max(worst, d)
    return worst


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--systems", nargs="+", default=list(SYSTEMS), choices=SYSTEMS)
    ap.add_argument("--out", default=str(HERE / "BODIES.md"))
    ap.add_argument("--states", type=int, default=10, help="random admissible states for the agreement check")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds allowed to a KanesMethod run")
    args = ap.parse_args(argv)
    _preimport()
    import nhstudy
    rng = np.random.default_rng(0)
    rows, failed = [], []
    for name in args.systems:
        model = nhstudy.load_system(system_path(name))
        coords = reduced(model)[0]
        states = random_states(name, model, args.states, rng)
        ours = run_child(nhstudy_side, (name, states), timeout=3600)
        kane = run_child(kane_side, (name, states, args.timeout), timeout=args.timeout + 600)
        row = dict(name=name, ours=ours, kane=kane, err=None, n=len(coords),
                   m=len(model.nonholonomic) + len([h for h in model.holonomic if not h.eliminate]))
        for side, r in (("nhstudy", ours), ("KanesMethod", kane)):
            if "error" in r:
                failed.append(f"{name}: the {side} side raised:\n{r['error']}")
        if "compile_error" in ours:
            failed.append(f"{name}: nhstudy.compile failed: {ours['compile_error'][:600]}")
        if "rhs" in ours and "rhs" in kane:
            row["err"] = compare(ours["rhs"], kane["rhs"], coords)
            if not row["err"] <= 1e-8:
                failed.append(f"{name}: nhstudy and KanesMethod accelerations differ by {row['err']:.2e} > 1e-8")
        if "rhs_c" in ours and "rhs" in ours:
            row["err_c"] = compare(ours["rhs"], ours["rhs_c"], coords)
            if not row["err_c"] <= 1e-12:
                failed.append(f"{name}: the c and llvm right-hand sides differ by {row['err_c']:.2e} > 1e-12")
        if "cy_err" in kane and not kane["cy_err"] <= 1e-8:
            failed.append(f"{name}: PyDy-cython and the lambdified KanesMethod differ by {kane['cy_err']:.2e}")
        if "timeout" in kane:
            print(f"note: {name}: KanesMethod stopped after {kane['timeout']:.0f} s; no agreement check",
                  file=sys.stderr)
        rows.append(row)
        print(summary(row), flush=True)
    text = render(rows, args)
    Path(args.out).write_text(text)
    print(text)
    for f in failed:
        print("FAIL: " + f, file=sys.stderr)
    return 1 if failed else 0


def _s(r, key, fmt="{:.2f}"):
    return fmt.format(r[key]) if key in r else "—"


def _cells(row, timeout):
    o, k = row["ours"], row["kane"]
    if "error" in o:
        ours = ["error"] * 4
    else:
        total = o["load"] + o["derive"] + o["compile"] if "compile" in o else None
        ours = [_s(o, "load"), _s(o, "derive"), _s(o, "compile") if "compile" in o else "fails",
                f"{total:.2f}" if total is not None else "—"]
    if "error" in k:
        theirs = ["error"] * 3
        ktotal = None
    elif "timeout" in k:
        theirs = [f"> {k['timeout']:.0f}", "—", f"> {k['timeout']:.0f}"]
        ktotal = None
    else:
        ktotal = k["kane"] + k["lam"]
        theirs = [_s(k, "kane"), _s(k, "lam"), f"{ktotal:.2f}"]
    ratio = (f"{(o['load'] + o['derive'] + o['compile']) / ktotal:.2f}"
             if ktotal and "compile" in o else "—")
    ratio_dc = (f"{(o['derive'] + o['compile']) / ktotal:.2f}" if ktotal and "compile" in o else "—")
    us_o, us_k = o.get("us"), k.get("us")
    rhs = [f"{us_o:.1f}" if us_o else "—", f"{us_k:.1f}" if us_k else "—",
           f"{us_o / us_k:.2f}" if us_o and us_k else "—"]
    err = f"{row['err']:.1e}" if row["err"] is not None else "—"
    return ours + theirs + [ratio, ratio_dc] + rhs + [err]


def summary(row):
    o, k = row["ours"], row["kane"]
    parts = [f"{row['name']:16s}"]
    if "compile" in o:
        parts.append(f"nhstudy load {o['load']:.2f} + derive {o['derive']:.2f} + compile {o['compile']:.2f} s")
    elif "compile_error" in o:
        parts.append(f"nhstudy load {o['load']:.2f} + derive {o['derive']:.2f} s, compile FAILED")
    else:
        parts.append("nhstudy ERROR")
    if "kane" in k:
        parts.append(f"KanesMethod {k['kane']:.2f} + lambdify {k['lam']:.2f} s")
    elif "timeout" in k:
        parts.append(f"KanesMethod > {k['timeout']:.0f} s")
    else:
        parts.append("KanesMethod ERROR")
    if o.get("us") and k.get("us"):
        parts.append(f"rhs {o['us']:.1f} vs {k['us']:.1f} us")
    if row["err"] is not None:
        parts.append(f"max rel. diff {row['err']:.1e}")
    return " | ".join(parts)


def nhstudy_revision() -> str:
    """The checkout's commit, and whether nhstudy/ has uncommitted changes (measured as found)."""
    import subprocess
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "nhstudy"], cwd=ROOT, capture_output=True,
                               text=True, check=True).stdout.rstrip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown revision"
    if dirty:
        files = ", ".join(line[3:] for line in dirty.splitlines())
        return f"commit {head} plus uncommitted changes in {files}"
    return f"commit {head}"


def render(rows, args) -> str:
    import sympy
    import symengine
    import scipy
    import nhstudy
    backend = next((r["ours"]["backend"] for r in rows if "backend" in r["ours"]), "—")
    lines = [
        "# Body-form systems: nhstudy vs sympy.physics.mechanics KanesMethod",
        "",
        f"Measured by `python benchmarks/bench_bodies.py` on {platform.machine()} ({os.cpu_count()} cores), "
        f"Python {platform.python_version()}, sympy {sympy.__version__}, symengine {symengine.__version__}, "
        f"numpy {np.__version__}, scipy {scipy.__version__}, nhstudy {nhstudy.__version__} ({nhstudy_revision()}), "
        f"backend {backend}. "
        "Each side of each system runs in its own fresh process (libraries imported before timing), one after "
        "the other; other work on the "
        "machine inflates every number, so read the ratios.",
        "",
        "nhstudy: `load_system` + `derive` (Lagrange-d'Alembert) + `compile`, cold (NHSTUDY_NO_CACHE=1).",
        "KanesMethod: the same model on nhstudy's `Tree` (frames and points, built untimed), then timed:",
        "point velocities, RigidBody objects, gravity, `KanesMethod` (u = q', rolling rows as velocity",
        "constraints with dependent speeds; the bicycle's front-contact height as a configuration",
        "constraint with the pitch dependent) and `kanes_equations`; lambdify = parameter values",
        "substituted in `mass_matrix_full` and `forcing_full` and `sympy.lambdify(..., cse=True)`.",
        "rhs: one evaluation of (q', u'), best of 5 (KanesMethod: the lambdified matrices and",
        "`numpy.linalg.solve`). Ratios are nhstudy / KanesMethod (below 1: nhstudy faster). max rel. diff:",
        f"max over {args.states} random admissible states of max |difference| / max(1, max |rhs|).",
        "",
        "| system | n, m | nhstudy load [s] | derive [s] | compile [s] | nhstudy total [s] | kanes_equations [s] "
        "| lambdify [s] | Kane total [s] | ratio total | ratio derive+compile | nhstudy rhs [us] | Kane rhs [us] "
        "| ratio | max rel. diff |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['name']} | {r['n']}, {r['m']} | " + " | ".join(_cells(r, args.timeout)) + " |")
    lines += [
        "",
        "n: coordinates after elimination; m: constraint rows (rolling rows, plus kept holonomic). ratio total:",
        "nhstudy load + derive + compile over Kane total; ratio derive+compile leaves out nhstudy's load, which",
        "builds the same Tree and generates T, V and the constraint rows (the KanesMethod side takes those",
        "rows from the loaded model, converted to its speeds inside the timed part, and builds the Tree",
        "untimed), so the fair figure lies between the two ratios.",
        "",
        "Both sides share the kinematics (the Tree) and the constraint rows generated from the system file:",
        "the agreement checks the equations of motion and their numerical solution, not the contact",
        "geometry (tests/input/test_bodies.py checks contact points by brute force and the bicycle against",
        "Meijaard et al.'s Table 2). The rattleback's z is eliminated on both sides (its solution and rate",
        "substituted in the mass centre's velocity); the Chaplygin ball's contact height is identically zero",
        "(no constraint); the bicycle keeps the front-contact height as KanesMethod's configuration",
        "constraint, pitch dependent, independent speeds roll, steer and rear-wheel rates, dependent x, y,",
        "pitch, yaw and front-wheel rates, velocity constraints in the order rear x, rear y, height rate,",
        "front x, front y. In the file's order (height rate last, dependent yaw before pitch) sympy's symbolic",
        "LU in KanesMethod picks a pivot that vanishes identically (the front rows' yaw and pitch columns are",
        "parallel once the rear rows are eliminated), and the lambdified equations are NaN at every state.",
    ]
    notes = []
    for r in rows:
        o, k = r["ours"], r["kane"]
        if "compile_error" in o:
            notes.append(f"- {r['name']}: `nhstudy.compile` failed: `{o['compile_error'][:300]} ...`")
        if "error" in o:
            notes.append(f"- {r['name']}: the nhstudy side raised: `{o['error'].strip().splitlines()[-1]}`")
        if "error" in k:
            notes.append(f"- {r['name']}: the KanesMethod side raised: `{k['error'].strip().splitlines()[-1]}`")
        if "timeout" in k:
            notes.append(f"- {r['name']}: KanesMethod + lambdify stopped after {k['timeout']:.0f} s.")
    lines += [
        "",
        "## The right-hand side against PyDy-Cython",
        "",
        "PyDy's `generate_ode_function(..., generator='cython')` on the same `mass_matrix_full` and",
        "`forcing_full` (parameter values substituted; its build includes the C compile). nhstudy llvm is",
        "the default backend; nhstudy c the same equations with backend c (core and unrolled solve as one",
        "C function; its build a whole compile with backend c: the C code written and built). One evaluation",
        "of (q', u'), best of 5.",
        "c = llvm: max relative difference of the two nhstudy right-hand sides over the states above.",
        "",
        "| system | nhstudy llvm rhs [us] | nhstudy c build [s] | nhstudy c rhs [us] | PyDy-Cython build [s] "
        "| PyDy-Cython rhs [us] | llvm / Cython | c / Cython | c = llvm |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o, k = r["ours"], r["kane"]
        us_o, us_c, us_cy = o.get("us"), o.get("us_c"), k.get("us_cy")
        cy_build = (_s(k, "cy_build") if "cy_build" in k else
                    f"> {k['cy_timeout']:.0f}" if "cy_timeout" in k else "fails" if "cy_error" in k else "—")
        lines.append(
            f"| {r['name']} | {us_o:.1f} | {_s(o, 'c_build')} | {_s(o, 'us_c')} | {cy_build} | "
            f"{_s(k, 'us_cy', '{:.1f}')} | {f'{us_o / us_cy:.2f}' if us_o and us_cy else '—'} | "
            f"{f'{us_c / us_cy:.2f}' if us_c and us_cy else '—'} | "
            f"{_s(r, 'err_c', '{:.1e}')} |"
            if us_o else f"| {r['name']} | — | — | — | — | — | — | — | — |")
        if "cy_error" in k:
            notes.append(f"- {r['name']}: PyDy-Cython could not be built: `{k['cy_error']}`")
    if notes:
        lines += ["", "Failures and timeouts:", ""] + notes
    trees = ", ".join(f"{r['name']} {r['kane']['tree']:.2f} s" for r in rows if "tree" in r["kane"])
    ops = ", ".join(f"{r['name']} {r['kane']['ops_mm']} + {r['kane']['ops_f']}" for r in rows
                    if "ops_mm" in r["kane"])
    lines += ["", f"Untimed on the KanesMethod side: building the `Tree` ({trees}); nhstudy's load includes "
                  "its own Tree and the generation of T, V and the constraint rows."]
    if ops:
        lines += ["", f"Size of KanesMethod's mass_matrix_full + forcing_full (sympy count_ops): {ops}."]
    lines += ["", "Targets of the issue: rattleback and Chaplygin ball derive + compile under 30 s, the bicycle "
                  "under 60 s.", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
