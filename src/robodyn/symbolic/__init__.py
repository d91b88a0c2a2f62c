"""Symbolic dynamic models: Lagrange and Newton-Euler derivations, output, code generation.

The same :class:`robodyn.Model` as the numeric core, seen through SymPy
(:func:`symbolic_model`: joint variables q, q̇, q̈ as symbols; every parameter numeric
or a readable symbol — m1, l1, lc1, Izz1_c, Ia1, Fv1 …;
docs/conventions.md, "Parameter names"):

- :func:`lagrange`: the lectures' Lagrange method (per-body Jacobians, B(q),
  Christoffel symbols, C, G, Γ);
- :func:`newton_euler`: the recursive Newton-Euler model in customized (SYMORO) form,
  every intermediate a named symbol, structural zeros and ones removed;
- :func:`equivalent`: the two agree (an exact normal-form proof, or a numeric spot
  check that says so);
- :func:`compact`, :func:`tau_terms`, :func:`to_latex`, :func:`report`: trigsimp'd
  forms, the lectures' inertial / centrifugal / Coriolis / gravity split, LaTeX and a
  Markdown/LaTeX report;
- :func:`generate`: straight-line Python, Numba or C with common sub-expressions
  shared and its operation count; :func:`compile_dynamics`: a robot's compiled
  inverse dynamic model (``robodyn.compile_dynamics``);
- :func:`simplify`, :func:`compare`: the lectures' simplifications and their error.

Conventions: docs/conventions.md; the symbolic page: docs/symbolic.md.
"""

from .codegen import TARGETS, CompiledFunction, GeneratedCode, find_c_compiler, generate
from .compiled import CompiledDynamics, compile_dynamics
from .equivalence import Equivalence, equivalent
from .lagrange_method import LagrangeResult, lagrange
from .latex import compact, report, tau_terms, to_latex
from .newton_euler_method import NewtonEulerResult, newton_euler
from .simplification import TorqueError, compare, simplify
from .view import CATEGORIES, SymbolicModel, symbolic_model

__all__ = [
    "CATEGORIES",
    "TARGETS",
    "CompiledDynamics",
    "CompiledFunction",
    "Equivalence",
    "GeneratedCode",
    "LagrangeResult",
    "NewtonEulerResult",
    "SymbolicModel",
    "TorqueError",
    "compact",
    "compare",
    "compile_dynamics",
    "equivalent",
    "find_c_compiler",
    "generate",
    "lagrange",
    "newton_euler",
    "report",
    "simplify",
    "symbolic_model",
    "tau_terms",
    "to_latex",
]
