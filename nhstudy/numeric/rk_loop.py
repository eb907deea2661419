"""The explicit Runge-Kutta step loop (RK23, RK45, DOP853) as C, for the backend-c module
(nhstudy.numeric.native): scipy's step logic, its tables read from scipy at build time and written
as exact doubles. nhstudy.simulate.native_loop drives it."""
from __future__ import annotations

import numpy as np

__all__ = ["LOOP_METHODS", "loop_fields"]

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


def loop_fields() -> dict:
    """The step loop's code and its entry in the module's method table; none where scipy's tables
    are not of the shapes it was written for (the right-hand side is built all the same)."""
    try:
        loop = _LOOP % {"tableaus": _tableaus()}
    except (RuntimeError, AttributeError, ImportError):
        return {"loop": "", "loop_entry": ""}
    return {"loop": loop, "loop_entry": '    {"steps", (PyCFunction)(void (*)(void))steps, METH_FASTCALL, '
                                         '"accepted Runge-Kutta steps"},\n'}
