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

from .rk_loop import LOOP_METHODS, loop_fields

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
                  flag0=2 * n, flag1=2 * n + 1, rtol=float(rtol), **loop_fields())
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
