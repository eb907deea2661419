"""The right-hand side as one C function (backend ``c``): the core (q', K, r, the power) and the
unrolled solve written out as straight-line C, built with the machine's C compiler into a small
extension module, and called as one function of (t, x).

Why: through symengine's LLVM wrapper the two native calls of ``NumericProblem.rhs`` cost about
1.2 us each whatever their size; the arithmetic itself is well under a microsecond at n = 10. Here
one C call parses (t, x), evaluates both blocks and returns a new array. Where anything is unusual
(an argument that is not a contiguous float vector of the right length, a pivot flag below
SINGULAR_RTOL, a result that is not finite) it calls the problem's own path instead, which solves
by LU or raises the located error: the C function only ever takes the fast path.

The module also evaluates each block at N points (``core_rows``, ``solve_rows``: the matrices,
``rhs_many``, the multipliers and the Jacobian use them), so a c problem compiles no LLVM copy of
them. The cost is the compiler's: a C build per compiled problem (0.2 s more than llvm's compile
on a small system, about the same on the bicycle; the numbers are in benchmarks/RESULTS.md and
BODIES.md), which is why this is a choice (``NHSTUDY_BACKEND=c`` or ``compile(..., backend="c")``)
and not the default. The built module lives in memory only: nhstudy caches no compiled code, and a
problem pickled for another process is compiled for llvm (once, when first pickled).

Constants are written as exact doubles (``%.17g``) from a table, never through the printer's 15
digits; every other expression is symengine's own C printer.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from functools import partial

import numpy as np

__all__ = ["native_unavailable", "NativeRhs", "NativeBlock", "build_native", "LOOP_METHODS"]


def _compiler():
    """The C compiler: $CC if set (and then only it), else Python's own, else cc or gcc."""
    if os.environ.get("CC"):
        return shutil.which(os.environ["CC"].split()[0])
    own = (sysconfig.get_config_var("CC") or "cc").split()[0]
    return shutil.which(own) or shutil.which("cc") or shutil.which("gcc")


def _includes():
    return [sysconfig.get_paths()["include"], np.get_include()]


def native_unavailable() -> str | None:
    """Why the ``c`` backend cannot be used here, or None when it can."""
    try:
        import symengine  # noqa: F401
    except ImportError:
        return "symengine is not installed (pip install symengine)"
    if _compiler() is None:
        cc = os.environ.get("CC")
        return (f"the C compiler CC={cc!r} was not found" if cc else
                "no C compiler was found (install gcc, or set CC)")
    py, npy = _includes()
    if not os.path.exists(os.path.join(py, "Python.h")):
        return f"the Python headers are missing ({py}/Python.h; install python3-dev)"
    if not os.path.exists(os.path.join(npy, "numpy", "arrayobject.h")):
        return f"numpy's C headers are missing ({npy})"
    return None


CHUNK = 150      # statements per C function: gcc's optimizer is superlinear in a function's length

# the only calls the generated code may make: C's math library, as symengine prints it
C_FUNCTIONS = frozenset("sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh exp log "
                        "log10 sqrt cbrt pow fabs fmin fmax floor ceil".split())
_CALL = re.compile(r"([A-Za-z_]\w*)\s*\(")


def _exact_float(se, a) -> float:
    """The double nearest to the number a (symengine's float() of 10**40 is one ulp off)."""
    if isinstance(a, se.Integer):
        return float(int(a))
    if isinstance(a, se.Rational):
        return int(a.p) / int(a.q)          # Python's int division rounds correctly
    return float(a)


def _pull_common_factors(se, e):
    """``e`` with, in every sum, the factor most of its terms share taken out, again and again:
    u*a + u*b + u*c + d -> u*(a + b + c) + d, one multiplication instead of three. (After CSE
    the forcing of a large chain is such sums of a velocity times temporaries: 8919 -> 6922
    multiplications in the core of the 30-link pendulum.) Mathematically equal; the rounding is
    that of the factored form."""
    def factors(t):
        if isinstance(t, se.Mul):
            return [a for a in t.args if not isinstance(a, se.Number)]
        return [] if isinstance(t, se.Number) else [t]

    def total(terms):
        if len(terms) == 1:
            return walk(terms[0])
        count = {}
        for t in terms:
            for f in set(factors(t)):
                count[f] = count.get(f, 0) + 1
        best, uses = max(count.items(), key=lambda kv: kv[1], default=(None, 0))
        if uses < 2:
            return se.Add(*[walk(t) for t in terms])
        inside, outside = [], []
        for t in terms:
            if best in factors(t):
                if isinstance(t, se.Mul):
                    args = list(t.args)
                    args.remove(best)
                    inside.append(se.Mul(*args))
                else:                      # the term is the factor itself
                    inside.append(se.Integer(1))
            else:
                outside.append(t)
        pulled = walk(best) * total(inside)
        return pulled + total(outside) if outside else pulled

    def walk(x):
        if isinstance(x, se.Add):
            return total(list(x.args))
        if x.args:
            new = [walk(a) for a in x.args]
            return x.func(*new) if any(n is not a for n, a in zip(new, x.args)) else x
        return x
    return walk(e)


def _c_block(se, exprs, name, inputs, out, constants):
    """C functions ``name_0, name_1, ...`` and the calls of them in order: symengine's CSE of
    ``exprs``, the temporaries in a work array w (so that the code can be cut into short functions:
    one function of 5000 statements took gcc 28 s at -O2, cut into pieces it takes a second), output
    i to out[i]. Every number that is not a small integer goes to the ``constants`` table (exact
    digits). Returns (definitions, calls, temporaries used)."""
    replacements, reduced = se.cse(list(exprs))
    replacements = [(sym, _pull_common_factors(se, e)) for sym, e in replacements]
    reduced = [_pull_common_factors(se, e) for e in reduced]
    index = {sym: k for k, (sym, _) in enumerate(replacements)}
    # a temporary used only in the function that computes it is a local (kept in a register);
    # one read by a later function goes to the work array w
    last = [k // CHUNK for k in range(len(replacements))]
    for j, e in enumerate([e for _, e in replacements] + list(reduced)):
        for a in e.free_symbols:
            k = index.get(a)
            if k is not None:
                last[k] = max(last[k], j // CHUNK)
    shared = [k for k in range(len(replacements)) if last[k] != k // CHUNK]
    slot = {k: i for i, k in enumerate(shared)}
    work = {sym: se.Symbol(f"w[{slot[k]}]" if k in slot else f"t{k}") for sym, k in index.items()}
    table = {}

    def c(e):
        subs = {a: work[a] for a in e.free_symbols if a in work}
        for a in e.atoms(se.Number):
            if isinstance(a, se.Integer) and abs(int(a)) < 2 ** 31:
                continue
            if a not in table:
                table[a] = se.Symbol(f"C[{len(constants)}]")
                constants.append(_exact_float(se, a))
            subs[a] = table[a]
        code = se.ccode(e.xreplace(subs) if subs else e)
        calls = set(_CALL.findall(code)) - C_FUNCTIONS
        if calls:
            raise ValueError(f"the c backend cannot write {', '.join(sorted(calls))} in C "
                             f"(it writes only {', '.join(sorted(C_FUNCTIONS))})")
        return code
    lines = [f"    {'' if k in slot else 'const double '}{work[sym]} = {c(e)};"
             for k, (sym, e) in enumerate(replacements)]
    lines += [f"    {out}[{i}] = {c(e)};" for i, e in enumerate(reduced)]
    defs, calls = [], []
    for j in range(0, max(len(lines), 1), CHUNK):
        fname = f"{name}_{j // CHUNK}"
        defs.append(f"static void {fname}(const double *restrict {inputs}, double *restrict {out}, "
                    f"double *restrict w) {{\n" + "\n".join(lines[j:j + CHUNK]) + "\n}")
        calls.append(f"    {fname}({inputs}, {out}, w);")
    return "\n\n".join(defs), "\n".join(calls), len(shared)


_LOOP = r"""/* ---- the explicit Runge-Kutta step loop (RK23, RK45, DOP853), scipy's step logic in C ----------
   The state y = (q, u, W) has NY = NX + 1 entries: W' is the power of the forces (the core's last
   output) when use_power, else 0. One call takes up to max_steps accepted steps, writes each one's
   (t, y), cumulative evaluations and sample count, and the samples at the grid times inside it (the
   same interpolant as scipy's dense output). A stage off the fast path (a pivot flag, a value that
   is not finite) or a step below scipy's minimum ends the call with code FALLBACK and the state at
   the start of that step: the caller takes that step through scipy, which gives its own answer. */

typedef struct {
    int S;               /* stages of the step (K has S + 1 rows: the last is f(t + h, y_new)) */
    int dop;             /* DOP853: its error norm, 3 extra stages and its interpolant */
    int acols;           /* columns of A as stored */
    int pcols;           /* columns of P (RK23/RK45 interpolant) */
    double expo;         /* -1 / (error estimator order + 1) */
    const double *A, *B, *C, *E, *P, *E3, *E5, *D;
} tableau;

%(tableaus)s

enum { CHUNK_FULL = 0, FINISHED = 1, FALLBACK = 2 };

typedef struct {
    double *b, *o, *s, *w;
    int use_power;
    long nfev;
} evaluator;

/* F(t, y) into out; 0 off the fast path (the caller's own rhs decides there) */
static int eval_F(evaluator *ev, double t, const double *y, double *out) {
    ev->nfev++;
    ev->b[0] = t;
    memcpy(ev->b + 1, y, NX * sizeof(double));
    core(ev->b, ev->o, ev->w);
    solve(ev->o, ev->s, ev->w);
    if (!(ev->s[FLAG0] > PIVOT_RTOL && ev->s[FLAG1] > PIVOT_RTOL)) return 0;
    for (int i = 0; i < NX; i++) {
        if (!isfinite(ev->s[i])) return 0;
        out[i] = ev->s[i];
    }
    out[NX] = ev->use_power ? ev->o[POWER_AT] : 0.0;
    return isfinite(out[NX]);
}

/* y + h * sum_j a[j] K[j] (j < s): scipy's y + np.dot(K[:s].T, a[:s]) * h */
static void stage_point(const double *y, const double *K, const double *a, int s, double h, double *out) {
    for (int i = 0; i < NY; i++) {
        double acc = 0.0;
        for (int j = 0; j < s; j++) acc += K[j * NY + i] * a[j];
        out[i] = y[i] + acc * h;
    }
}

static double py_min(double a, double b) { return b < a ? b : a; }     /* Python's min(a, b) */
static double py_max(double a, double b) { return b > a ? b : a; }     /* Python's max(a, b) */

static double error_norm(const tableau *tb, const double *K, double h, const double *scale) {
    if (tb->dop) {
        double s5 = 0.0, s3 = 0.0;
        for (int i = 0; i < NY; i++) {
            double e5 = 0.0, e3 = 0.0;
            for (int j = 0; j <= tb->S; j++) { e5 += K[j * NY + i] * tb->E5[j]; e3 += K[j * NY + i] * tb->E3[j]; }
            e5 /= scale[i];
            e3 /= scale[i];
            s5 += e5 * e5;
            s3 += e3 * e3;
        }
        double n5 = sqrt(s5), n3 = sqrt(s3);
        double e5 = n5 * n5, e3 = n3 * n3;           /* np.linalg.norm(err5) ** 2 */
        if (e5 == 0.0 && e3 == 0.0) return 0.0;
        return fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * NY);
    }
    double sum = 0.0;
    for (int i = 0; i < NY; i++) {
        double e = 0.0;
        for (int j = 0; j <= tb->S; j++) e += K[j * NY + i] * tb->E[j];
        e = e * h / scale[i];
        sum += e * e;
    }
    return sqrt(sum) / sqrt((double)NY);
}

/* the state at x = (tk - t_old) / h of the step just taken: RK23/RK45 y_old + h Q p(x) with
   Q = K^T P; DOP853 the nested form of its 7 coefficient rows F (built once per step) */
static void dense_at(const tableau *tb, const double *K, const double *F, const double *y_old, double h,
                     double x, double *out) {
    if (tb->dop) {
        for (int i = 0; i < NY; i++) {
            double v = 0.0;
            for (int r = 6; r >= 0; r--) {
                v += F[r * NY + i];
                v *= ((6 - r) %% 2 == 0) ? x : 1.0 - x;
            }
            out[i] = v + y_old[i];
        }
        return;
    }
    double p[8];
    p[0] = x;
    for (int j = 1; j < tb->pcols; j++) p[j] = p[j - 1] * x;
    for (int i = 0; i < NY; i++) {
        double acc = 0.0;
        for (int j = 0; j < tb->pcols; j++) {
            double q = 0.0;
            for (int s = 0; s <= tb->S; s++) q += K[s * NY + i] * tb->P[s * tb->pcols + j];
            acc += q * p[j];
        }
        out[i] = h * acc + y_old[i];
    }
}

/* DOP853's interpolant: the 3 extra stages, then F; 0 off the fast path */
static int dop853_interpolant(const tableau *tb, evaluator *ev, double *K, double t_old, double h,
                              const double *y_old, const double *y_new, const double *f_new, double *F,
                              double *tmp) {
    for (int s = tb->S + 1; s < tb->S + 4; s++) {
        stage_point(y_old, K, tb->A + s * tb->acols, s, h, tmp);
        if (!eval_F(ev, t_old + tb->C[s] * h, tmp, K + s * NY)) return 0;
    }
    for (int i = 0; i < NY; i++) {
        double dy = y_new[i] - y_old[i], f_old = K[i];
        F[i] = dy;
        F[NY + i] = h * f_old - dy;
        F[2 * NY + i] = 2 * dy - h * (f_new[i] + f_old);
        for (int r = 0; r < 4; r++) {
            double acc = 0.0;
            for (int s = 0; s < tb->S + 4; s++) acc += tb->D[r * (tb->S + 4) + s] * K[s * NY + i];
            F[(3 + r) * NY + i] = h * acc;
        }
    }
    return 1;
}

/* one accepted step from (t, y, f, h_abs) as scipy's RungeKutta._step_impl takes it: 1, or 0 to
   fall back (nothing is changed then) */
static int one_step(const tableau *tb, evaluator *ev, double *t, double *y, double *f, double *h_abs_io,
                    double *h_out, double t_bound, double max_step, double rtol, const double *atol,
                    double *K, double *y_new, double *tmp, double *scale) {
    double t0 = *t;
    double min_step = 10 * fabs(nextafter(t0, INFINITY) - t0);
    double h_abs = *h_abs_io;
    if (h_abs > max_step) h_abs = max_step;
    else if (h_abs < min_step) h_abs = min_step;
    int rejected = 0;
    for (;;) {
        if (h_abs < min_step) return 0;
        double h = h_abs, t_new = t0 + h;
        if (t_new - t_bound > 0) t_new = t_bound;
        h = t_new - t0;
        h_abs = fabs(h);
        memcpy(K, f, NY * sizeof(double));
        for (int s = 1; s < tb->S; s++) {
            stage_point(y, K, tb->A + s * tb->acols, s, h, tmp);
            if (!eval_F(ev, t0 + tb->C[s] * h, tmp, K + s * NY)) return 0;
        }
        for (int i = 0; i < NY; i++) {
            double acc = 0.0;
            for (int j = 0; j < tb->S; j++) acc += K[j * NY + i] * tb->B[j];
            y_new[i] = y[i] + h * acc;
        }
        if (!eval_F(ev, t0 + h, y_new, K + tb->S * NY)) return 0;
        for (int i = 0; i < NY; i++) scale[i] = atol[i] + py_max(fabs(y[i]), fabs(y_new[i])) * rtol;
        double norm = error_norm(tb, K, h, scale);
        if (norm < 1) {
            double factor = norm == 0 ? MAX_FACTOR : py_min(MAX_FACTOR, SAFETY * pow(norm, tb->expo));
            if (rejected) factor = py_min(1, factor);
            *h_abs_io = h_abs * factor;
            *h_out = h;
            *t = t_new;
            return 1;
        }
        h_abs *= py_max(MIN_FACTOR, SAFETY * pow(norm, tb->expo));
        rejected = 1;
    }
}

static int checked(PyObject *o, int type, npy_intp size, const char *what) {
    if (!PyArray_Check(o) || PyArray_TYPE((PyArrayObject *)o) != type || !PyArray_IS_C_CONTIGUOUS((PyArrayObject *)o)
        || !PyArray_ISWRITEABLE((PyArrayObject *)o) || (size >= 0 && PyArray_SIZE((PyArrayObject *)o) != size)) {
        PyErr_Format(PyExc_TypeError, "steps: %%s is not a writeable contiguous array of the expected size", what);
        return 0;
    }
    return 1;
}

/* steps(ipar, par, atol, y, f, grid, samples, T, Y, NF, KS, buffer)
   ipar (int64): [method 0 RK23 / 1 RK45 / 2 DOP853, next sample k (in/out), steps wanted,
                  steps taken (out), code (out), use_power]
   par (float): [t (in/out), h_abs (in/out), t_bound, max_step, rtol, h of the last step (out)]
   y, f (NY, in/out): the state and F there; grid (G), samples (G x NY, rows k.. written);
   T (L), Y (L x NY), NF (L x 2, int64: evaluations after the step, and after its interpolant),
   KS (L, int64: the next sample after the step), L >= steps wanted; buffer: the problem's input
   buffer (its runtime parameters are read from it). */
static PyObject *steps(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 12) {
        PyErr_SetString(PyExc_TypeError, "steps(ipar, par, atol, y, f, grid, samples, T, Y, NF, KS, buffer)");
        return NULL;
    }
    if (!checked(args[0], NPY_INT64, 6, "ipar") || !checked(args[1], NPY_DOUBLE, 6, "par")
        || !checked(args[2], NPY_DOUBLE, NY, "atol") || !checked(args[3], NPY_DOUBLE, NY, "y")
        || !checked(args[4], NPY_DOUBLE, NY, "f") || !checked(args[5], NPY_DOUBLE, -1, "grid")
        || !checked(args[7], NPY_DOUBLE, -1, "T") || !checked(args[11], NPY_DOUBLE, NBUF, "buffer"))
        return NULL;
    npy_int64 *ip = (npy_int64 *)PyArray_DATA((PyArrayObject *)args[0]);
    npy_intp G = PyArray_SIZE((PyArrayObject *)args[5]), L = PyArray_SIZE((PyArrayObject *)args[7]);
    if (ip[0] < 0 || ip[0] > 2 || ip[2] < 0 || ip[2] > L || ip[1] < 0 || ip[1] > G) {
        PyErr_SetString(PyExc_ValueError, "steps: method, sample index or step count out of range");
        return NULL;
    }
    if (!checked(args[6], NPY_DOUBLE, G * NY, "samples") || !checked(args[8], NPY_DOUBLE, L * NY, "Y")
        || !checked(args[9], NPY_INT64, L * 2, "NF") || !checked(args[10], NPY_INT64, L, "KS"))
        return NULL;
    const tableau *tb = ip[0] == 0 ? &RK23_TB : ip[0] == 1 ? &RK45_TB : &DOP853_TB;
    double *par = (double *)PyArray_DATA((PyArrayObject *)args[1]);
    const double *atol = (double *)PyArray_DATA((PyArrayObject *)args[2]);
    double *y = (double *)PyArray_DATA((PyArrayObject *)args[3]), *f = (double *)PyArray_DATA((PyArrayObject *)args[4]);
    const double *grid = (double *)PyArray_DATA((PyArrayObject *)args[5]);
    double *samples = (double *)PyArray_DATA((PyArrayObject *)args[6]);
    double *T = (double *)PyArray_DATA((PyArrayObject *)args[7]), *Y = (double *)PyArray_DATA((PyArrayObject *)args[8]);
    npy_int64 *NF = (npy_int64 *)PyArray_DATA((PyArrayObject *)args[9]), *KS = (npy_int64 *)PyArray_DATA((PyArrayObject *)args[10]);
    const double *buffer = (double *)PyArray_DATA((PyArrayObject *)args[11]);

    int rows = tb->S + 4;
    double *mem = malloc(sizeof(double) * (NBUF + NCORE + NSOL + NWORK + rows * NY + 7 * NY + 6 * NY));
    if (mem == NULL) return PyErr_NoMemory();
    evaluator ev = {mem, mem + NBUF, mem + NBUF + NCORE, mem + NBUF + NCORE + NSOL, (int)ip[5], 0};
    double *K = ev.w + NWORK, *F = K + rows * NY, *y_new = F + 7 * NY, *y_old = y_new + NY, *f_new = y_old + NY,
           *tmp = f_new + NY, *scale = tmp + NY, *xs = scale + NY;
    (void)xs;
    memcpy(ev.b, buffer, NBUF * sizeof(double));
    double t = par[0], h_abs = par[1], t_bound = par[2], max_step = par[3], rtol = par[4], h = par[5];
    npy_intp k = (npy_intp)ip[1], wanted = (npy_intp)ip[2], taken = 0;
    int code = CHUNK_FULL;
    Py_BEGIN_ALLOW_THREADS
    while (taken < wanted) {
        double t_old = t, h_try = h_abs;
        memcpy(y_old, y, NY * sizeof(double));
        long before = ev.nfev;
        if (!one_step(tb, &ev, &t, y, f, &h_try, &h, t_bound, max_step, rtol, atol, K, y_new, tmp, scale)) {
            ev.nfev = before; code = FALLBACK; break;
        }
        long after_step = ev.nfev;
        memcpy(f_new, K + tb->S * NY, NY * sizeof(double));
        /* the samples inside the step: the interpolant once, where one is strictly inside */
        npy_intp k0 = k;
        int built = 0, ok = 1;
        while (k < G && grid[k] <= t) {
            double *row = samples + k * NY;
            if (grid[k] < t) {
                if (tb->dop && !built) {
                    if (!dop853_interpolant(tb, &ev, K, t_old, h, y_old, y_new, f_new, F, tmp)) { ok = 0; break; }
                    built = 1;
                }
                dense_at(tb, K, F, y_old, h, (grid[k] - t_old) / h, row);
            } else {
                memcpy(row, y_new, NY * sizeof(double));
            }
            k++;
        }
        if (!ok) {                             /* back to the start of the step, for scipy to take it */
            t = t_old; k = k0; memcpy(y, y_old, NY * sizeof(double)); ev.nfev = before; code = FALLBACK; break;
        }
        h_abs = h_try;
        memcpy(y, y_new, NY * sizeof(double));
        memcpy(f, f_new, NY * sizeof(double));
        T[taken] = t;
        memcpy(Y + taken * NY, y, NY * sizeof(double));
        NF[2 * taken] = after_step;
        NF[2 * taken + 1] = ev.nfev;
        KS[taken] = k;
        taken++;
        if (t - t_bound >= 0) { code = FINISHED; break; }
    }
    Py_END_ALLOW_THREADS
    free(mem);
    par[0] = t; par[1] = h_abs; par[5] = h;
    ip[1] = k; ip[3] = taken; ip[4] = code;
    Py_RETURN_NONE;
}
"""


_TEMPLATE = r"""
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <math.h>
#include <string.h>
#include <stdlib.h>

#define NX %(nx)d
#define NY (NX + 1)
#define NBUF %(nbuf)d
#define NCORE %(ncore)d
#define NSOL %(nsol)d
#define NWORK %(nwork)d
#define FLAG0 %(flag0)d
#define FLAG1 %(flag1)d
#define PIVOT_RTOL %(rtol)r
#define POWER_AT (NCORE - 1)

static const double C[] = {%(constants)s};

%(core)s

%(solve)s

static void core(const double *restrict a, double *restrict o, double *restrict w) {
%(core_calls)s
}

static void solve(const double *restrict o, double *restrict s, double *restrict w) {
%(solve_calls)s
}

/* rhs(buffer, core_out, fallback, t, x): buffer = [t, x, runtime parameters] (written here),
   core_out the core's output (read back by the caller for the power); fallback(t, x) is called
   for whatever is not the fast path. */
static PyObject *rhs(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "rhs(buffer, core_out, fallback, t, x)");
        return NULL;
    }
    PyObject *t = args[3], *x = args[4];
    PyArrayObject *buf = (PyArrayObject *)args[0], *out = (PyArrayObject *)args[1];
    if (!PyArray_Check(args[0]) || !PyArray_Check(args[1]) || PyArray_TYPE(buf) != NPY_DOUBLE
        || PyArray_TYPE(out) != NPY_DOUBLE || PyArray_SIZE(buf) != %(nbuf)d
        || PyArray_SIZE(out) != %(ncore)d || !PyArray_IS_C_CONTIGUOUS(buf) || !PyArray_IS_C_CONTIGUOUS(out)) {
        PyErr_SetString(PyExc_TypeError, "rhs: the buffers are not the problem's own");
        return NULL;
    }
    if (!PyArray_Check(x)) goto slow;
    PyArrayObject *xa = (PyArrayObject *)x;
    if (PyArray_TYPE(xa) != NPY_DOUBLE || PyArray_NDIM(xa) != 1 || PyArray_DIM(xa, 0) != %(nx)d
        || !PyArray_IS_C_CONTIGUOUS(xa)) goto slow;
    double tv = PyFloat_AsDouble(t);
    if (tv == -1.0 && PyErr_Occurred()) { PyErr_Clear(); goto slow; }
    double *b = (double *)PyArray_DATA(buf), *o = (double *)PyArray_DATA(out);
    b[0] = tv;
    memcpy(b + 1, PyArray_DATA(xa), %(nx)d * sizeof(double));
    double w[%(nwork)d], s[%(nsol)d];
    core(b, o, w);
    solve(o, s, w);
    if (!(s[%(flag0)d] > %(rtol)r && s[%(flag1)d] > %(rtol)r)) goto slow;
    for (int i = 0; i < %(nx)d; i++) if (!isfinite(s[i])) goto slow;
    npy_intp dim = %(nx)d;
    PyObject *res = PyArray_SimpleNew(1, &dim, NPY_DOUBLE);
    if (res == NULL) return NULL;
    memcpy(PyArray_DATA((PyArrayObject *)res), s, %(nx)d * sizeof(double));
    return res;
slow:
    return PyObject_CallFunctionObjArgs(args[2], t, x, NULL);
}

/* the blocks one by one, at N points (the rows of contiguous float arrays), for everything that is
   not rhs itself: core_rows(inputs, outputs), solve_rows(core outputs, solutions) */
static int rows_of(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t nin, Py_ssize_t nout,
                   double **in, double **res, Py_ssize_t *count) {
    if (nargs != 2 || !PyArray_Check(args[0]) || !PyArray_Check(args[1])) {
        PyErr_SetString(PyExc_TypeError, "expected two float arrays (inputs, outputs)");
        return -1;
    }
    PyArrayObject *a = (PyArrayObject *)args[0], *b = (PyArrayObject *)args[1];
    if (PyArray_TYPE(a) != NPY_DOUBLE || PyArray_TYPE(b) != NPY_DOUBLE || !PyArray_IS_C_CONTIGUOUS(a)
        || !PyArray_IS_C_CONTIGUOUS(b) || !PyArray_ISWRITEABLE(b)) {
        PyErr_SetString(PyExc_TypeError, "expected contiguous float64 arrays, the second writeable");
        return -1;
    }
    Py_ssize_t na = PyArray_SIZE(a), nb = PyArray_SIZE(b);
    if (na %% nin != 0 || nb != (na / nin) * nout) {
        PyErr_Format(PyExc_ValueError, "expected N rows of %%zd inputs and N rows of %%zd outputs; found %%zd and %%zd values",
                     nin, nout, na, nb);
        return -1;
    }
    *in = (double *)PyArray_DATA(a);
    *res = (double *)PyArray_DATA(b);
    *count = na / nin;
    return 0;
}

/* name(inputs, outputs): block at each of the N rows */
#define ROWS(name, block, nin, nout)                                                          \
static PyObject *name(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {            \
    double *in, *res, w[%(nwork)d];                                                          \
    Py_ssize_t count;                                                                        \
    if (rows_of(args, nargs, nin, nout, &in, &res, &count) < 0) return NULL;                 \
    for (Py_ssize_t i = 0; i < count; i++) block(in + i * (nin), res + i * (nout), w);       \
    Py_RETURN_NONE;                                                                          \
}

ROWS(core_rows, core, %(nbuf)d, %(ncore)d)
ROWS(solve_rows, solve, %(ncore)d, %(nsol)d)

%(loop)s

static PyMethodDef methods[] = {
%(loop_entry)s    {"rhs", (PyCFunction)(void (*)(void))rhs, METH_FASTCALL, "the right-hand side"},
    {"core_rows", (PyCFunction)(void (*)(void))core_rows, METH_FASTCALL, "the core at N points"},
    {"solve_rows", (PyCFunction)(void (*)(void))solve_rows, METH_FASTCALL, "the unrolled solve at N points"},
    {NULL, NULL, 0, NULL}
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "%(name)s", NULL, -1, methods};

PyMODINIT_FUNC PyInit_%(name)s(void) {
    import_array();
    return PyModule_Create(&module);
}
"""


# the methods the C step loop takes, by their index in its ``steps`` call
LOOP_METHODS = ("RK23", "RK45", "DOP853")


def _c_array(name, values) -> str:
    values = np.asarray(values, dtype=float).ravel()
    return f"static const double {name}[] = {{{', '.join(f'{v:.17g}' for v in values)}}};"


def _tableaus() -> str:
    """scipy's own Butcher tables, error weights, interpolant coefficients and step-size factors, read
    from scipy.integrate._ivp at build time and written as exact doubles (never typed by hand)."""
    from scipy.integrate._ivp import dop853_coefficients as dop, rk
    out = [f"#define SAFETY {rk.SAFETY:.17g}", f"#define MIN_FACTOR {rk.MIN_FACTOR:.17g}",
           f"#define MAX_FACTOR {rk.MAX_FACTOR:.17g}"]
    for name in LOOP_METHODS:
        cls = getattr(rk, name)
        S = cls.n_stages
        if name == "DOP853":        # the full tables: the 3 extra stages of the interpolant follow the step's
            A, C, parts = dop.A, dop.C, {"E3": cls.E3, "E5": cls.E5, "D": cls.D}
            if A.shape != (S + 4, S + 4) or cls.D.shape != (4, S + 4) or dop.INTERPOLATOR_POWER != 7:
                raise RuntimeError("scipy's DOP853 tables are not of the shape the C step loop was written for")
        else:
            A, C, parts = cls.A, cls.C, {"E": cls.E, "P": cls.P}
        out.append(_c_array(f"{name}_A", A))
        out.append(_c_array(f"{name}_B", cls.B))
        out.append(_c_array(f"{name}_C", C))
        for key, v in parts.items():
            out.append(_c_array(f"{name}_{key}", v))
        ref = {key: (f"{name}_{key}" if key in parts else "NULL") for key in ("E", "P", "E3", "E5", "D")}
        pcols = cls.P.shape[1] if "P" in parts else 0
        expo = -1 / (cls.error_estimator_order + 1)              # as scipy computes it
        out.append(f"static const tableau {name}_TB = {{{S}, {int(name == 'DOP853')}, {A.shape[1]}, {pcols}, "
                   f"{expo:.17g}, {name}_A, {name}_B, {name}_C, {ref['E']}, {ref['P']}, {ref['E3']}, "
                   f"{ref['E5']}, {ref['D']}}};")
    return "\n".join(out)


def _loop_fields() -> dict:
    """The step loop's code and its entry in the module's method table; none where scipy's tables
    are not of the shapes it was written for (the right-hand side is built all the same)."""
    try:
        loop = _LOOP % {"tableaus": _tableaus()}
    except (RuntimeError, AttributeError, ImportError):
        return {"loop": "", "loop_entry": ""}
    return {"loop": loop, "loop_entry": '    {"steps", (PyCFunction)(void (*)(void))steps, METH_FASTCALL, '
                                         '"accepted Runge-Kutta steps"},\n'}


class NativeBlock:
    """One block of the C module (the core, or the unrolled solve) as the compiled vectors of
    backend.Compiled are used: ``f(values)`` for one point or rows of points, ``into(values, out)``
    and ``raw(values, out)`` (the C function itself) for one point."""
    backend = "c"

    def __init__(self, fn, nargs: int, size: int):
        self.raw, self.nargs, self.size = fn, nargs, size

    def into(self, values, out):
        self.raw(values, out)
        return out

    def __call__(self, values):
        values = np.ascontiguousarray(values, dtype=float)
        out = np.empty(values.shape[:-1] + (self.size,))
        self.raw(values, out)
        return out


class NativeRhs:
    """The built module: ``bind(...)`` gives its ``rhs`` on one problem's buffers, ``call(t, x)``;
    ``core`` and ``solve`` are its two blocks."""

    def __init__(self, module, source, sizes):
        self.module, self.source = module, source
        self.steps = getattr(module, "steps", None)    # the Runge-Kutta step loop (simulate/native_loop.py)
        nbuf, ncore, nsol = sizes
        self.core = NativeBlock(module.core_rows, nbuf, ncore)
        self.solve = NativeBlock(module.solve_rows, ncore, nsol)

    def bind(self, buffer, core_out, fallback):
        return partial(self.module.rhs, buffer, core_out, fallback)


def build_native(core_args, core_exprs, solve_args, solve_exprs, n: int, rtol: float) -> NativeRhs:
    """Write, compile and load the C function of one problem.

    ``core_exprs`` are symengine expressions of ``core_args`` (a[0], a[1], ...: t, q, u, runtime
    parameters, the buffer's order); ``solve_exprs`` of ``solve_args`` (o[0], o[1], ...: the core's
    outputs), in the order [q', u', flag_M, flag_S, lambda]. The names are the C code's own: the
    arguments are built with them, since renaming afterwards makes symengine's CSE take minutes.
    Raises RuntimeError with the compiler's message if the build fails."""
    import symengine as se
    why = native_unavailable()
    if why:
        raise RuntimeError(f"the c backend is not available: {why}")
    for prefix, names in (("a", core_args), ("o", solve_args)):
        if [str(s) for s in names] != [f"{prefix}[{i}]" for i in range(len(names))]:
            raise ValueError(f"build_native: the arguments must be named {prefix}[0], {prefix}[1], ...")
    constants = []
    core, core_calls, n_core = _c_block(se, core_exprs, "core", "a", "o", constants)
    solve, solve_calls, n_solve = _c_block(se, solve_exprs, "solve", "o", "s", constants)
    fields = dict(core=core, solve=solve, core_calls=core_calls, solve_calls=solve_calls,
                  nwork=max(n_core, n_solve, 1),
                  constants=", ".join(f"{c:.17g}" for c in constants) or "0.0",
                  nbuf=len(core_args), ncore=len(core_exprs), nx=2 * n, nsol=len(solve_exprs),
                  flag0=2 * n, flag1=2 * n + 1, rtol=float(rtol), **_loop_fields())
    digest = hashlib.sha256(repr(sorted(fields.items())).encode()).hexdigest()[:16]
    name = f"_nhstudy_rhs_{digest}"
    source = _TEMPLATE % dict(fields, name=name)
    return NativeRhs(_load(name, source), source, (fields["nbuf"], fields["ncore"], fields["nsol"]))


def _load(name, source):
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    with tempfile.TemporaryDirectory(prefix="nhstudy-c-") as tmp:
        src, lib = os.path.join(tmp, name + ".c"), os.path.join(tmp, name + suffix)
        with open(src, "w") as fh:
            fh.write(source)
        # built for this machine and loaded only here, so -march=native (as symengine's LLVM JIT
        # targets the host); -ffp-contract=off keeps every operation IEEE-rounded as written (no
        # fused multiply-adds), so the values do not depend on the CPU's features
        cmd = [_compiler(), *[f"-I{d}" for d in _includes()], "-O2", "-march=native", "-ffp-contract=off",
               "-shared", "-fPIC", "-fno-math-errno", "-w", src, "-o", lib, "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:               # a compiler that does not know the machine: generic code
            cmd.remove("-march=native")
            done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"the C build of the right-hand side failed ({' '.join(cmd[:1])}): "
                               f"{done.stderr.strip()[-2000:]}")
        spec = importlib.util.spec_from_file_location(name, lib)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)       # loaded before the folder goes: the mapping stays
    sys.modules.pop(name, None)
    return module
