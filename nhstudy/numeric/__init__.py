"""The numeric stage: ``compile(equations) -> NumericProblem``, fast callables with no per-call
sympy (the right-hand side with the multipliers eliminated, its matrices, the Jacobian, through
symengine's LLVM backend or the C module), and the bracket evaluated at states (``bracket``)."""
from __future__ import annotations

from .backend import available_backends, default_backend
from .errors import NotCompiledError, SingularSystemError
from .problem import NumericProblem

__all__ = ["compile", "NumericProblem", "SingularSystemError", "NotCompiledError", "require_problem",
           "available_backends", "default_backend"]


def _missing_step(obj, stage: str):
    from ..derive import Derivation, Equations
    from ..input.model import Model
    if isinstance(obj, Model):
        return NotCompiledError(
            f"{stage} needs a compiled NumericProblem, got the symbolic Model {obj.name!r}: derive it first "
            f"(nhstudy.derive(model)), then compile (nhstudy.compile(derivation.primary))")
    if isinstance(obj, Derivation):
        return NotCompiledError(
            f"{stage} needs a compiled NumericProblem, got the Derivation of {obj.model.name!r}: compile it "
            f"first (nhstudy.compile(derivation.primary))")
    if isinstance(obj, Equations):
        return NotCompiledError(
            f"{stage} needs a compiled NumericProblem, got the symbolic {obj.formulation} Equations of "
            f"{obj.system!r}: compile them first (nhstudy.compile(equations))")
    return NotCompiledError(f"{stage} needs a NumericProblem (from nhstudy.compile); got {type(obj).__name__}")


def require_problem(obj, stage: str = "this numeric stage") -> NumericProblem:
    """``obj`` if it is a NumericProblem; otherwise an error that names the missing step."""
    if isinstance(obj, NumericProblem):
        return obj
    raise _missing_step(obj, stage)


def compile(equations, parameters: dict | None = None, backend: str | None = None, runtime=()) -> NumericProblem:
    """Compile one formulation's Equations into a NumericProblem.

    Parameter values: ``equations.parameter_values`` overridden by ``parameters``. The parameters named
    in ``runtime`` stay inputs of the compiled code: ``problem.with_parameters({...})`` changes them
    without compiling again.
    """
    from ..derive import Equations
    if not isinstance(equations, Equations):
        from ..derive import Derivation
        from ..input.model import Model
        if isinstance(equations, Model):
            raise NotCompiledError(f"compile needs derived Equations, got the Model {equations.name!r}: derive "
                                   f"it first (nhstudy.derive(model).primary)")
        if isinstance(equations, Derivation):
            raise NotCompiledError("compile takes one formulation's Equations, got a whole Derivation: pass "
                                   "derivation.primary or derivation.equations[NAME]")
        raise NotCompiledError(f"compile needs Equations (from nhstudy.derive); got {type(equations).__name__}")
    values = dict(equations.parameter_values)
    if parameters:
        known = {p.name for p in equations.parameters}
        unknown = sorted(set(parameters) - known)
        if unknown:
            raise ValueError(f"unknown parameter(s) {', '.join(unknown)} for {equations.system}; "
                             f"known: {', '.join(sorted(known)) or 'none'}")
        values.update(parameters)
    return NumericProblem(equations, values, backend=backend, runtime=runtime)
