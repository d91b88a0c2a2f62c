"""Straight-line code from a symbolic dynamic model: Python (NumPy), Numba or C.

:func:`generate` prints a result's model as a function computing Γ(q, q̇, q̈) — and,
for a Lagrange result, B(q) and G(q) too — as one assignment per line, with
sin q_j and cos q_j computed once per joint and common sub-expressions shared
(``sympy.cse`` over the whole program, re-ordered so that every name is defined
before use). Symbolic parameters become named constants at the top of the source
(their model values by default), so the code reads and edits like a textbook model.
``GeneratedCode.op_count`` counts the operations of the printed code by the rule of
``robodyn.symbolic._program`` (a division counts as a multiplication, negation is
free, sin/cos/sign one function each): the figure SYMORO-style tools publish.

:meth:`GeneratedCode.compile` returns a callable with the numeric API's batching:
``f(q, qd, qdd)`` takes one state ``(n,)`` or a batch ``(..., n)`` and returns the
matching leading shape (``(..., n)`` for Γ and G, ``(..., n, n)`` for B), validating
its input as ``robodyn.inverse_dynamics`` does. The Python target is vectorised over
the batch (NumPy arrays through the same straight-line code); the Numba target
compiles a per-sample function and a serial and a ``prange`` batch loop (from a file in
the cache directory, so that Numba's on-disk cache works: ``$ROBODYN_CACHE_DIR``, else
``$XDG_CACHE_HOME/robodyn``, else ``~/.cache/robodyn``); the C target is compiled by the
system compiler (``$CC``, else ``cc``, ``gcc``, ``clang``) into a shared library
loaded with ctypes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .. import _validate
from ..model import Model
from ._build import c_runner, find_c_compiler, load_module, numba_runner
from ._program import Program, _split_mul
from .view import real_symbol

__all__ = ["TARGETS", "CompiledFunction", "GeneratedCode", "find_c_compiler", "generate"]

TARGETS = ("python", "numba", "c")
_SIGNATURES = {"tau": ("q", "qd", "qdd"), "B": ("q",), "G": ("q",)}


def _trig_program(exprs_by_output: dict, view, extra=()) -> Program:
    """A program whose assignments compute sin q_j, cos q_j once, and named extras."""
    subs, assigns = {}, []
    used = set()
    for exprs in exprs_by_output.values():
        for e in exprs:
            used |= sp.sympify(e).atoms(sp.sin, sp.cos)
    for _, e in extra:
        used |= e.atoms(sp.sin, sp.cos)
    for j in range(view.n):
        for f, name in ((sp.cos, "C"), (sp.sin, "S")):
            atom = f(view.q[j])
            if atom in used:
                s = real_symbol(f"{name}{j + 1}")
                subs[atom] = s
                assigns.append((s, atom))
    assigns += [(s, e.xreplace(subs)) for s, e in extra]
    outputs = {k: [sp.sympify(e).xreplace(subs) for e in v] for k, v in exprs_by_output.items()}
    return Program(assigns, outputs, (*view.q, *view.qd, *view.qdd))


def _programs(result) -> dict[str, Program]:
    """The programs to print: ``{"tau": …}`` and, for Lagrange results, ``"B"``, ``"G"``."""
    view, n = result.view, result.view.n
    if result.method == "newton_euler":
        return {"tau": result.program}
    bsym = [[real_symbol(f"B{min(i, j) + 1}_{max(i, j) + 1}") for j in range(n)] for i in range(n)]
    csym = [[real_symbol(f"C{i + 1}_{j + 1}") for j in range(n)] for i in range(n)]
    gsym = [real_symbol(f"G{i + 1}") for i in range(n)]
    extra = [(bsym[i][j], result.B[i, j]) for i in range(n) for j in range(i, n)]
    extra += [(csym[i][j], result.C[i, j]) for i in range(n) for j in range(n)]
    extra += [(gsym[i], result.G[i]) for i in range(n)]
    tau = [
        sum((bsym[i][j] * view.qdd[j] + csym[i][j] * view.qd[j] for j in range(n)), gsym[i])
        + result.F[i]
        + result.K[i]
        for i in range(n)
    ]
    return {
        "tau": _trig_program({"tau": tau}, view, extra),
        "B": _trig_program({"B": list(result.B)}, view),
        "G": _trig_program({"G": list(result.G)}, view),
    }


class _Printer:
    """Prints expressions as the target's source, in the shape :func:`count_ops` counts."""

    def __init__(self, target: str):
        self.target = target
        if target == "c":
            self.funcs = {sp.sin: "sin", sp.cos: "cos", sp.sign: "rd_sign", sp.Abs: "fabs"}
            self.sqrt, self.pow = "sqrt", "pow"
        elif target == "numba":
            self.funcs = {
                sp.sin: "math.sin",
                sp.cos: "math.cos",
                sp.sign: "np.sign",
                sp.Abs: "abs",
            }
            self.sqrt, self.pow = "math.sqrt", "math.pow"
        else:
            self.funcs = {sp.sin: "np.sin", sp.cos: "np.cos", sp.sign: "np.sign", sp.Abs: "np.abs"}
            self.sqrt, self.pow = "np.sqrt", "np.power"

    @staticmethod
    def number(x) -> str:
        return repr(float(x))

    def __call__(self, e) -> str:
        e = sp.sympify(e)
        if e.is_Symbol:
            return e.name
        if e.is_Number:
            return self.number(e)
        if e.is_Add:
            out = ""
            for k, term in enumerate(e.args):
                neg = term.could_extract_minus_sign()
                body = self.factor(-term) if neg else self(term)
                out += ("-" if neg else "") + body if k == 0 else (" - " if neg else " + ") + body
            return out
        if e.is_Mul:
            coeff, num, den = _split_mul(e)
            sign = "-" if coeff < 0 else ""
            parts = ([] if abs(coeff) == 1 else [self.number(abs(coeff))]) + [
                self.factor(f) for f in num
            ]
            text = "*".join(parts) if parts else "1.0"
            if den:
                d = [self.factor(f) for f in den]
                text += "/" + (d[0] if len(d) == 1 and not den[0].is_Pow else f"({'*'.join(d)})")
            return sign + text
        if e.is_Pow:
            return self.power(e)
        for f, name in self.funcs.items():
            if isinstance(e, f):
                return f"{name}({self(e.args[0])})"
        raise ValueError(f"cannot print {e} ({type(e).__name__}) for the {self.target} target")

    def power(self, e) -> str:
        k = e.exp
        if k.is_Integer and k > 0:
            return "*".join([self.factor(e.base)] * int(k))
        if k.is_Integer and k < 0:
            return f"1.0/({'*'.join([self.factor(e.base)] * int(-k))})"
        if k == sp.S.Half:
            return f"{self.sqrt}({self(e.base)})"
        return f"{self.pow}({self(e.base)}, {self(k)})"

    def factor(self, e) -> str:
        """``e`` as a factor of a product: sums and negative numbers in parentheses."""
        text = self(e)
        if e.is_Add or (e.is_Number and e < 0) or (e.is_Mul and e.could_extract_minus_sign()):
            return f"({text})"
        return text


def _indexing(target, array, k, batch_python) -> str:
    if target == "c" or not batch_python:
        return f"{array}[{k}]"
    return f"{array}[:, {k}]"


def _body(prog: Program, function: str, target: str, n: int, indent: str) -> list[str]:
    """The statements of one function: unpack inputs, assignments, outputs."""
    pr = _Printer(target)
    py_batch = target == "python"
    lines = []
    used = set()
    for _, e in prog.assignments:
        used |= e.free_symbols
    for e in prog.output_exprs():
        used |= sp.sympify(e).free_symbols
    decl = "const double " if target == "c" else ""
    end = ";" if target == "c" else ""
    for name in _SIGNATURES[function]:
        for j in range(n):
            s = real_symbol(f"{name}{j + 1}")
            if s in used:
                lines.append(f"{decl}{s.name} = {_indexing(target, name, j, py_batch)}{end}")
    for s, e in prog.assignments:
        lines.append(f"{decl}{s.name} = {pr(e)}{end}")
    key = next(iter(prog.outputs))
    outs = prog.outputs[key]
    for k, e in enumerate(outs):
        if function == "B":
            i, j = divmod(k, n)
            if target == "c":
                target_ref = f"out[{k}]"
            elif py_batch:
                target_ref = f"out[:, {i}, {j}]"
            else:
                target_ref = f"out[{i}, {j}]"
        else:
            target_ref = _indexing(target, "out", k, py_batch)
        lines.append(f"{target_ref} = {pr(e)}{end}")
    return [indent + line for line in lines]


def _parameters(programs: dict, values: dict) -> dict[sp.Symbol, float]:
    """The symbols the programs read that are neither inputs nor assigned: parameters."""
    free = set()
    for prog in programs.values():
        defined = {s for s, _ in prog.assignments} | set(prog.inputs)
        for _, e in prog.assignments:
            free |= e.free_symbols - defined
        for e in prog.output_exprs():
            free |= sp.sympify(e).free_symbols - defined
    missing = sorted((s.name for s in free if s not in values), key=str)
    if missing:
        raise ValueError(f"no numeric values for the parameters {missing}; pass values=")
    return {s: float(values[s]) for s in sorted(free, key=str)}


_ONE_SIGNATURE = "Tuple((float64[::1], boolean))(float64[::1], float64[::1], float64[::1])"
_TAU_ONE = f"""@njit("{_ONE_SIGNATURE}", cache=True)
def tau_one(q, qd, qdd):
    \"\"\"One state, checked: (tau, ok); ok is False for a wrong length or a non-finite
    value (the caller then raises the validating error). The explicit signature makes
    Numba refuse (TypeError) anything but three contiguous float64 vectors.\"\"\"
    out = np.empty({{n}})
    if q.shape[0] != {{n}} or qd.shape[0] != {{n}} or qdd.shape[0] != {{n}}:
        return out, False
    for j in range({{n}}):
        if not (np.isfinite(q[j]) and np.isfinite(qd[j]) and np.isfinite(qdd[j])):
            return out, False
    tau_sample(q, qd, qdd, out)
    return out, True
"""


def _source(programs, target, n, params, title) -> str:
    pr = _Printer(target)
    head = f"Generated by robodyn.symbolic.generate: {title}."
    if target == "c":
        lines = [f"/* {head} */", "#include <math.h>", ""]
        lines.append(
            "static inline double rd_sign(double x) { return (double)((x > 0.0) - (x < 0.0)); }"
        )
        for s, v in params.items():
            lines.append(f"static const double {s.name} = {pr.number(v)};")
        for fn, prog in programs.items():
            args = ", ".join(f"const double *{a}" for a in _SIGNATURES[fn])
            stride = n * n if fn == "B" else n
            lines += ["", f"static void {fn}_sample({args}, double *out) {{"]
            lines += _body(prog, fn, target, n, "    ")
            lines += ["}", ""]
            ptrs = ", ".join(f"{a} + s * {n}" for a in _SIGNATURES[fn])
            lines += [
                f"void {fn}_batch(long count, {args}, double *out) {{",
                f"    for (long s = 0; s < count; ++s) {fn}_sample({ptrs}, out + s * {stride});",
                "}",
            ]
        return "\n".join(lines) + "\n"
    lines = [
        f'"""{head}"""',
        "",
        "import math  # noqa: F401",
        "",
        "import numpy as np  # noqa: F401",
    ]
    if target == "numba":
        lines.append("from numba import njit, prange")
    lines.append("")
    for s, v in params.items():
        lines.append(f"{s.name} = {pr.number(v)}")
    for fn, prog in programs.items():
        args = ", ".join(_SIGNATURES[fn])
        shape = f"({n}, {n})" if fn == "B" else f"({n},)"
        if target == "python":
            lines += ["", ""]
            lines.append(f"def {fn}({args}, out):")
            lines.append(
                f'    """{fn} of a batch: inputs (N, {n}), out (N, *{shape}), in place."""'
            )
            lines += _body(prog, fn, target, n, "    ")
            continue
        lines += ["", "", "@njit(cache=True)", f"def {fn}_sample({args}, out):"]
        lines.append(f'    """{fn} of one sample: inputs ({n},), out {shape}, in place."""')
        lines += _body(prog, fn, target, n, "    ")
        sl = ", ".join(f"{a}[s]" for a in _SIGNATURES[fn])
        for variant, deco, rng in (
            ("serial", "@njit(cache=True)", "range"),
            ("parallel", "@njit(cache=True, parallel=True)", "prange"),
        ):
            lines += ["", "", deco, f"def {fn}_{variant}({args}, out):"]
            lines.append(f"    for s in {rng}({_SIGNATURES[fn][0]}.shape[0]):")
            lines.append(f"        {fn}_sample({sl}, out[s])")
        if fn == "tau":
            lines += ["", "", *_TAU_ONE.format(n=n).splitlines()]
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class GeneratedCode:
    """Source code of a dynamic model, its operation count, and a way to run it.

    Attributes:
        target: ``"python"``, ``"numba"`` or ``"c"``.
        source: the code (functions ``tau`` and, for Lagrange results, ``B`` and ``G``;
            Numba adds ``*_sample``/``*_serial``/``*_parallel`` and ``tau_one``, C
            ``*_batch``).
        op_count: ``{"mul", "add", "func"}`` of the Γ function as printed (the rule of
            ``robodyn.symbolic._program``: a division counts as a multiplication).
        op_counts: the same for every function generated.
        functions: the names generated (``("tau",)`` or ``("tau", "B", "G")``).
        parameters: the named constants the source defines (symbol name -> value).
        model: the numeric model (for input validation).
        programs: the printed straight-line programs, by function.
    """

    target: str
    source: str
    op_count: dict
    op_counts: dict
    functions: tuple[str, ...]
    parameters: dict
    model: Model
    programs: dict = field(repr=False, default_factory=dict)

    def compile(self, function: str = "tau") -> CompiledFunction:
        """A callable for one generated function (``"tau"``, ``"B"`` or ``"G"``).

        ``tau``: ``f(q, qd, qdd) -> (..., n)``; ``B``: ``f(q) -> (..., n, n)``; ``G``:
        ``f(q) -> (..., n)``; one state or a batch, like ``robodyn.inverse_dynamics``.
        Raises ``RuntimeError`` for the C target when no compiler is found.
        """
        if function not in self.functions:
            raise ValueError(f"function must be one of {self.functions}, got {function!r}")
        if self.target == "python":
            namespace = {}
            exec(compile(self.source, "<robodyn generated>", "exec"), namespace)
            runner = namespace[function]
        elif self.target == "numba":
            runner = numba_runner(load_module(self.source, self.model.name), function)
        else:
            runner = c_runner(self.source, function, len(_SIGNATURES[function]))
        return CompiledFunction(self.model, function, runner, self)


class CompiledFunction:
    """A compiled generated function with the numeric API's batching and validation."""

    def __init__(self, model: Model, function: str, runner, code: GeneratedCode):
        self.model = model
        self.function = function
        self.code = code
        self._runner = runner
        self.__doc__ = (
            f"{function}{_SIGNATURES[function]} of {model.name!r}, generated "
            f"({code.target}); one state (n,) or a batch (..., n)."
        )

    def __call__(self, *args):
        names = _SIGNATURES[self.function]
        if len(args) != len(names):
            raise TypeError(
                f"{self.function} takes {len(names)} arguments {names}, got {len(args)}"
            )
        arrays, lead = _validate.states(self.model, *zip(args, names, strict=True))
        n = self.model.n
        count = arrays[0].shape[0]
        out = np.empty((count, n, n) if self.function == "B" else (count, n))
        self._runner(*arrays, out)
        return out.reshape((*lead, *out.shape[1:]))


def generate(result, target: str = "python", *, values: dict | None = None) -> GeneratedCode:
    """Straight-line code for a :func:`lagrange` or :func:`newton_euler` result.

    Args:
        result: the symbolic model.
        target: ``"python"`` (NumPy, vectorised over the batch), ``"numba"`` or ``"c"``.
        values: numbers for symbolic parameters (symbol or name -> value); default the
            model's own (``result.view.values``).

    Returns:
        A :class:`GeneratedCode`; ``.source`` the text, ``.op_count`` the cost of Γ,
        ``.compile()`` the callable.
    """
    if target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")
    vals = dict(result.view.values)
    for k, v in (values or {}).items():
        vals[real_symbol(k) if isinstance(k, str) else k] = v
    programs = {k: p.with_cse() for k, p in _programs(result).items()}
    params = _parameters(programs, vals)
    n = result.view.n
    title = f"{result.method} model of {result.model.name!r} ({n} joints)"
    counts = {k: p.op_count() for k, p in programs.items()}
    return GeneratedCode(
        target=target,
        source=_source(programs, target, n, params, title),
        op_count=counts["tau"],
        op_counts=counts,
        functions=tuple(programs),
        parameters={s.name: v for s, v in params.items()},
        model=result.model,
        programs=programs,
    )
