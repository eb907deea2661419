"""Simulation: registered solvers (every scipy ``solve_ivp`` method and nhstudy's own ``nhrattle``),
initial states solved from the constraints, stabilization, and the driver that records failures."""
from __future__ import annotations

from . import nhrattle as _nhrattle  # noqa: F401  (registers nhrattle)
from . import scipy_methods as _scipy_methods  # noqa: F401  (registers the scipy methods)
from .base import SOLVERS, Solver, register_solver, solver_class
from .driver import SimResult, integrate
from .initial import initial_problems, initial_state
from .nhrattle import NHRattle, rattle_applicability
from .system import SimSystem, domain_functions, project_state, random_admissible_states

__all__ = ["SOLVERS", "Solver", "register_solver", "solver_class", "SimResult",
           "integrate", "initial_state", "initial_problems", "NHRattle", "rattle_applicability", "SimSystem",
           "project_state", "random_admissible_states", "domain_functions"]
