"""Turn derived SymPy expressions into NumPy kernels and LaTeX fragments.

Each kernel is a plain function of NumPy arrays (broadcasting over all its
arguments) whose body is the common-subexpression-eliminated expression printed by
SymPy's NumPy printer.  The output is deterministic, so a fresh derivation can be
compared byte for byte with the checked-in module (tests/test_generated_fresh.py).
"""

import argparse
import ast
import json
import math
import dataclasses
import re
import pathlib
import sys
from fractions import Fraction

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

ROOT = pathlib.Path(__file__).resolve().parent.parent
KERNELS_DIR = ROOT / "rprsym" / "_generated"
TEX_DIR = KERNELS_DIR / "tex"


@dataclasses.dataclass
class Kernel:
    """One generated function.

    name: Python name; args: input symbols, in order; outputs: expressions, flat
    in row-major order; summary: the docstring's first line; returns: what the
    result is (shape, unit, meaning); shape: trailing shape of the result, () for a
    single scalar output, (k,) for k outputs, (3, 3) for a matrix; notes: an
    optional paragraph (the equation it implements, how it was proved); scalar: emit the
    scalar twin (see scalar_form) instead of the array kernel; intervals: also emit the interval
    twin (see interval_twin_source), for the certificates' compiled batches.
    """

    name: str
    args: tuple
    outputs: list
    summary: str
    returns: str
    shape: tuple
    notes: str = ""
    scalar: bool = False
    intervals: bool = False


COS_ALPHA, SIN_ALPHA = sp.symbols("cos_alpha sin_alpha", real=True)


def scalar_form(kernel):
    """The kernel's scalar twin, `<name>_scalar`: the same outputs, returned as a flat tuple.

    Its body is plain float arithmetic and numpy's elementary functions, with no array call, so a
    compiled loop (numba's njit, rprsym.kinematics.compiled) can call it one point at a time.  An
    angle alpha becomes two arguments, cos_alpha and sin_alpha: the loop computes them once per
    pose for all the kernels it calls there (the outputs must depend on alpha only through them).
    """
    args, outputs = kernel.args, list(kernel.outputs)
    alpha = next((a for a in args if str(a) == "alpha"), None)
    if alpha is not None:
        outputs = [sp.sympify(e).subs({sp.cos(alpha): COS_ALPHA, sp.sin(alpha): SIN_ALPHA}) for e in outputs]
        if any(e.has(alpha) for e in outputs):
            raise ValueError(f"{kernel.name}: alpha left after substituting cos and sin")
        i = args.index(alpha)
        args = args[:i] + (COS_ALPHA, SIN_ALPHA) + args[i + 1 :]
    summary = kernel.summary.rstrip(".") + " (scalar form, for compiled loops)."
    return dataclasses.replace(kernel, name=f"{kernel.name}_scalar", args=args, outputs=outputs, summary=summary, scalar=True,
                               intervals=False)  # a twin of the array kernel only


# The docstrings' Parameters sections: consecutive arguments of a group are documented together.
ARGUMENT_GROUPS = (
    (("x", "y"), "array_like", "Position of B1 in the base frame (length unit)."),
    (("alpha",), "array_like", "Platform angle: the angle of B1->B2 from the x-axis (rad)."),
    (("cos_alpha", "sin_alpha"), "float", "cos and sin of the platform angle alpha (the angle of B1->B2 from the x-axis)."),
    (("rho1", "rho2", "rho3"), "array_like", "Leg length(s) |A_i B_i| (length unit), > 0."),
    (("theta1", "theta2", "theta3"), "array_like",
     "Direction(s) of the leg(s) A_i -> B_i from the x-axis (rad); B1 = rho1 (cos theta1, sin theta1)."),
    (("a2x", "a3x", "a3y", "d1", "b3x", "b3y"), "float or array_like",
     "The geometry, ``Manipulator.kernel_geometry``: A2 = (a2x, 0), A3 = (a3x, a3y),\n"
     "d1 = |B1B2| and B3 = (b3x, b3y) = d3 (cos beta, sin beta) in the platform frame."),
)
BROADCAST_NOTE = (
    "All arguments broadcast against each other (NumPy rules; ``...`` above is the broadcast shape)\n"
    "and share one length unit.  Object arrays of python-flint ``arb`` balls are accepted and give\n"
    "rigorous enclosures (integer powers are written as products, so a ball containing 0 squares to\n"
    "a valid ball); so are rprsym.core.intervals.Interval arguments, a batch of intervals on float\n"
    "arrays rounded outward (the result is an Interval)."
)

SCALAR_NOTE = (
    "Takes floats and returns floats: no array call, so numba's njit compiles it.  The array\n"
    "kernel's expressions with cos(alpha) and sin(alpha) as arguments, one common-subexpression\n"
    "elimination."
)


def parameters_section(args, scalar=False):
    """numpydoc Parameters section of a kernel taking `args` (symbols); floats for a scalar twin."""
    names = [str(a) for a in args]
    lines = ["Parameters", "----------"]
    i = 0
    while i < len(names):
        group = next(g for g in ARGUMENT_GROUPS if names[i] in g[0])
        j = i
        while j < len(names) and names[j] in group[0]:
            j += 1
        lines.append(f"{', '.join(names[i:j])} : {'float' if scalar else group[1]}")
        lines += ["    " + line for line in group[2].splitlines()]
        i = j
    return lines


# The docstrings' examples: a value of each argument (the paper's robot supplies the geometry).
EXAMPLE_VALUES = {"x": "10.0", "y": "12.0", "alpha": "0.7", "cos_alpha": "np.cos(0.7)", "sin_alpha": "np.sin(0.7)",
                  "rho1": "17.0", "rho2": "16.2", "rho3": "16.6", "theta1": "1.0", "theta2": "2.0", "theta3": "2.5"}
GEOMETRY_ARGS = ("a2x", "a3x", "a3y", "d1", "b3x", "b3y")


def examples_section(kernel):
    """numpydoc Examples section: the kernel on the paper's robot; an array kernel over a batch of 5
    values of its first argument (the batch's axis comes first), a scalar twin against its array kernel."""
    names = [str(a) for a in kernel.args if str(a) not in GEOMETRY_ARGS]
    lines = ["Examples", "--------", ">>> import numpy as np", ">>> from rprsym import Manipulator, kernels",
             ">>> g = Manipulator.paper().kernel_geometry"]
    if kernel.scalar:
        array_args = ", ".join("0.7" if n == "cos_alpha" else EXAMPLE_VALUES[n] for n in names if n != "sin_alpha")
        args = ", ".join(EXAMPLE_VALUES[n] for n in names)
        base = kernel.name.removesuffix("_scalar")
        return lines + [f">>> bool(np.allclose(kernels.{kernel.name}({args}, **g), np.ravel(kernels.{base}({array_args}, **g))))", "True"]
    if not names:
        return lines + [f">>> kernels.{kernel.name}(**g).shape", str(tuple(kernel.shape))]
    args = ", ".join([f"np.full(5, {EXAMPLE_VALUES[names[0]]})"] + [EXAMPLE_VALUES[n] for n in names[1:]])
    return lines + [f">>> kernels.{kernel.name}({args}, **g).shape", str((5,) + tuple(kernel.shape))]


def docstring(kernel, ops):
    """numpydoc docstring of a kernel."""
    lines = [kernel.summary, ""]
    if kernel.notes:
        lines += kernel.notes.strip().splitlines() + [""]
    lines += parameters_section(kernel.args, kernel.scalar) + [""]
    shape = "(...)" if kernel.shape == () else "(..., " + ", ".join(str(n) for n in kernel.shape) + ")"
    if kernel.scalar:
        count = 1 if kernel.shape == () else math.prod(kernel.shape)
        kind = "float" if count == 1 else f"tuple of {count} floats (row-major)"
        lines += ["Returns", "-------", kind]
    else:
        lines += ["Returns", "-------", f"ndarray, shape {shape}"]
    lines += ["    " + line for line in kernel.returns.strip().splitlines()]
    lines += ["", "Notes", "-----"] + (SCALAR_NOTE if kernel.scalar else BROADCAST_NOTE).splitlines()
    lines += ["", f"Generated: {ops} operations after common-subexpression elimination.", ""]
    return lines + examples_section(kernel)


@dataclasses.dataclass
class Constant:
    """A module-level numeric constant (a nested list of exact numbers)."""

    name: str
    value: sp.Matrix
    doc: str


class _Printer(NumPyPrinter):
    """NumPy printer writing x**n, n = 2..4, as x*x*...*x.

    Identical for floats; for python-flint balls it matters: arb's x**2 of a ball
    containing 0 is nan (a real power), while x*x is a valid enclosure.
    """

    def _print_Pow(self, expr, rational=False):
        if expr.exp.is_Integer and 2 <= expr.exp <= 4:
            base = self.parenthesize(expr.base, 1000)  # atoms bare, anything else in parentheses
            return "*".join([base] * int(expr.exp))
        return super()._print_Pow(expr, rational=rational)


def _printer():
    return _Printer({"fully_qualified_modules": True, "standard": "python3"})


def kernel_source(kernel):
    """Python source of one kernel, with its op count in the docstring."""
    replacements, reduced = sp.cse(kernel.outputs, symbols=sp.numbered_symbols("_c"), order="canonical")
    ops = sum(sp.count_ops(e) for _, e in replacements) + sum(sp.count_ops(e) for e in reduced)
    printer = _printer()
    arg_names = ", ".join(str(a) for a in kernel.args)
    body = [f"{sym} = {printer.doprint(expr)}" for sym, expr in replacements]
    # a scalar twin's constant outputs as floats: a tuple of one type, which numba indexes by a variable
    outs = ", ".join(repr(float(e)) if kernel.scalar and e.is_number else printer.doprint(e) for e in reduced)
    stacked = f"_stack({outs})"
    if kernel.scalar:
        body.append(f"return {outs}")
    elif kernel.shape == ():
        body.append(f"return _value({outs})")
    elif len(kernel.shape) == 1:
        body.append(f"return {stacked}")
    else:
        body.append(f"out = {stacked}")
        body.append(f"return out.reshape(out.shape[:-1] + {kernel.shape!r})")
    doc = docstring(kernel, ops)
    lines = [f"def {kernel.name}({arg_names}):", '    """' + doc[0]] + [("    " + line).rstrip() for line in doc[1:]] + ['    """']
    lines += ["    " + line for line in body]
    return "\n".join(lines) + "\n", ops


# The interval twin: the array kernel's printed statements, each operator a call of
# rprsym.core.interval_ops (imported as iv) on (lo, hi) pairs, in Python's own evaluation order.
_IV_OPS = {ast.Add: "add", ast.Sub: "sub", ast.Mult: "mul", ast.Div: "div"}
ANGLES = ("theta1", "theta2", "theta3", "alpha")

INTERVAL_NOTE = (
    "The array kernel's statements with each operation a call of rprsym.core.interval_ops, in\n"
    "the order Python evaluates them on rprsym.core.intervals.Interval arguments: the same bounds,\n"
    "one box at a time, so that numba compiles the loop (rprsym.model.compiled_kernels).  sin and\n"
    "cos come in as columns, enclosed by rprsym.core.intervals (no libm is trusted)."
)


def _exact(node):
    """The exact rational value of a printed constant expression (numbers, unary minus, + - * /)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
        return Fraction(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return -_exact(node.operand)
    if isinstance(node, ast.BinOp) and type(node.op) in _IV_OPS:
        a, b = _exact(node.left), _exact(node.right)
        operations = {ast.Add: lambda: a + b, ast.Sub: lambda: a - b, ast.Mult: lambda: a * b, ast.Div: lambda: a / b}
        return operations[type(node.op)]()
    raise ValueError(f"the constant {ast.unparse(node)!r} (a function of numbers) has no interval twin")


def _interval_expr(node, trig):
    """Source of the (lo, hi) pair of an expression node of a printed kernel; `trig` collects the
    sin_<angle> and cos_<angle> names it reads."""
    if not any(isinstance(n, ast.Name) and n.id != "numpy" for n in ast.walk(node)):  # numbers only: Python's own float
        exact = _exact(node)  # raises for a function of numbers (numpy.sqrt(2)): a float the kernel would take as exact
        value = float(eval(compile(ast.Expression(node), "<kernel>", "eval")))  # noqa: S307 (printed literals)
        if Fraction(value) != exact:  # e.g. -1/3: the array kernel on Intervals takes it as exact
            raise ValueError(f"the constant {ast.unparse(node)!r} is not a float exactly: no interval twin")
        return f"({value!r}, {value!r})"
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.BinOp) and type(node.op) in _IV_OPS:
        return f"iv.{_IV_OPS[type(node.op)]}({_interval_expr(node.left, trig)}, {_interval_expr(node.right, trig)})"
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return f"iv.neg({_interval_expr(node.operand, trig)})"
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and len(node.args) == 1:
        f, (arg,) = node.func.attr, node.args
        if f == "sqrt":
            return f"iv.sqrt({_interval_expr(arg, trig)})"
        if f in ("sin", "cos") and isinstance(arg, ast.Name) and arg.id in ANGLES:
            trig.add(f"{f}_{arg.id}")
            return f"{f}_{arg.id}"
    raise ValueError(f"no interval twin for {ast.unparse(node)!r}")


def interval_columns(kernel):
    """The input columns of a kernel's interval twin: its coordinates, then sin and cos of each angle."""
    names = [str(a) for a in kernel.args if str(a) not in GEOMETRY_ARGS]
    return names + [f"{f}_{a}" for a in names if a in ANGLES for f in ("sin", "cos")]


def interval_twin_source(kernel, source):
    """Source of the interval twin of a kernel, from the array kernel's `source`: `<name>_box` (one box:
    (lo, hi) pairs in, a tuple of pairs out) and `<name>_intervals(lo, hi, geometry, out_lo, out_hi)`
    (a batch of boxes, in a loop)."""
    body = ast.parse(source).body[0].body[1:]  # after the docstring
    columns = interval_columns(kernel)
    trig, lines, outputs = set(), [], []
    for statement in body:
        if isinstance(statement, ast.Assign) and statement.targets[0].id == "out":  # a matrix's reshape: flat here
            statement = ast.Return(statement.value)
        if isinstance(statement, ast.Assign):
            lines.append(f"{statement.targets[0].id} = {_interval_expr(statement.value, trig)}")
        elif isinstance(statement, ast.Return) and getattr(statement.value.func, "id", None) in ("_stack", "_value"):
            outputs = [_interval_expr(output, trig) for output in statement.value.args]
        elif not (outputs and isinstance(statement, ast.Return) and ast.unparse(statement.value).startswith("out.reshape(")):
            raise ValueError(f"no interval twin for the statement {ast.unparse(statement)!r} of {kernel.name}")
    if len(outputs) != math.prod(kernel.shape):
        raise ValueError(f"{kernel.name}'s interval twin has {len(outputs)} outputs, its shape {kernel.shape} holds {math.prod(kernel.shape)}")
    arguments = ", ".join(columns + list(GEOMETRY_ARGS))
    box = [
        f"def {kernel.name}_box({arguments}):",
        f'    """Interval twin of {kernel.name} on one box.',
        "",
        "    Each argument is a (lo, hi) pair of floats (sin_<angle> and cos_<angle> the enclosures of sin",
        "    and cos of the angle); returns the tuple of the outputs' pairs (row-major): the bounds the",
        f"    array kernel gives on Intervals.",
        "",
        "    Notes",
        "    -----",
        *["    " + line for line in INTERVAL_NOTE.splitlines()],
        '    """',
        *["    " + line for line in lines],
        "    return (" + ", ".join(outputs) + ("," if len(outputs) == 1 else "") + ")",
    ]
    reads = ", ".join([f"(lo[i, {j}], hi[i, {j}])" for j in range(len(columns))] + list(GEOMETRY_ARGS))
    doc = [
        f"Interval twin of {kernel.name} over a batch of boxes: {kernel.name}_box on each.",
        "",
        "Parameters",
        "----------",
        f"lo, hi : ndarray, shape (n, {len(columns)})",
        "    The boxes' bounds, columns " + ", ".join(columns),
        "    (rad for angles; sin and cos enclosed by rprsym.core.intervals).",
        "geometry : ndarray, shape (6, 2)",
        "    Bounds of " + ", ".join(GEOMETRY_ARGS) + " (``Manipulator.kernel_geometry``).",
        f"out_lo, out_hi : ndarray, shape (n, {len(outputs)})",
        f"    Filled with the bounds of {kernel.name}'s outputs (row-major).",
    ]
    loop = [f"def {kernel.name}_intervals(lo, hi, geometry, out_lo, out_hi):", '    """' + doc[0]]
    loop += [("    " + line).rstrip() for line in doc[1:]] + ['    """']
    loop += [f"    {g} = (geometry[{j}, 0], geometry[{j}, 1])" for j, g in enumerate(GEOMETRY_ARGS)]
    loop += ["    for i in range(lo.shape[0]):", f"        out = {kernel.name}_box({reads})"]
    loop += [f"        out_lo[i, {j}], out_hi[i, {j}] = out[{j}]" for j in range(len(outputs))]
    return "\n".join(box) + "\n\n\n" + "\n".join(loop) + "\n"


def constant_source(const):
    rows = [[float(v) for v in const.value.row(i)] for i in range(const.value.rows)]
    doc = "\n".join("# " + line for line in const.doc.strip().splitlines())
    return f"{doc}\n{const.name} = numpy.array({rows!r})\n"


def module_source(script, summary, items):
    """Whole module text: header, helper, constants and kernels."""
    parts = []
    total = 0
    for item in items:
        if isinstance(item, Kernel):
            src, ops = kernel_source(item)
            total += ops
        else:
            src = constant_source(item)
        parts.append(src)
    header = (
        f'"""{summary}\n\n'
        f"Generated by derivations/{script} with SymPy {sp.__version__}; {total} operations in all.\n"
        f"DO NOT EDIT: regenerate with `python derivations/{script}`.\n"
        '"""\n\n'
        "import numpy\n\n\n"
        "def _dtype(dtype):\n"
        "    # object arrays (python-flint balls, for the proofs) and complex arrays keep their type;\n"
        "    # integer and boolean inputs give floats\n"
        "    return dtype if dtype.kind in \"Oc\" else numpy.dtype(float)\n"
        "\n\n"
        "def _value(output):\n"
        "    if hasattr(output, \"lo\"):  # an interval (rprsym.core.intervals.Interval) stays one\n"
        "        return output\n"
        "    out = numpy.asarray(output)\n"
        "    return out.astype(_dtype(out.dtype))\n"
        "\n\n"
        "def _stack(*outputs):\n"
        "    # the outputs broadcast and stacked on a last axis; filled in place, which costs a third of\n"
        "    # numpy.stack(numpy.broadcast_arrays(...)) on the scalars the optimizers pass\n"
        "    intervals = [o for o in outputs if hasattr(o, \"lo\")]\n"
        "    if intervals:\n"
        "        return type(intervals[0]).stack(outputs)\n"
        "    arrays = [numpy.asarray(o) for o in outputs]\n"
        "    shapes = {a.shape for a in arrays}\n"
        "    shape = shapes.pop() if len(shapes) == 1 else numpy.broadcast_shapes(*shapes)\n"
        "    out = numpy.empty(shape + (len(arrays),), _dtype(numpy.result_type(*arrays)))\n"
        "    for i, a in enumerate(arrays):\n"
        "        out[..., i] = a\n"
        "    return out\n"
    )
    return header + "\n\n" + "\n\n".join(parts)


def twins_module_source(script, summary, items):
    """The interval twins' module of a kernel module's items (None when no kernel has intervals=True):
    each kernel's `<name>_box` and `<name>_intervals`, and INTERVAL_TWINS.  A module of its own, so that
    the proof checker, which imports the kernels, does not import the interval arithmetic."""
    twins = [item for item in items if isinstance(item, Kernel) and item.intervals]
    if not twins:
        return None
    parts = [interval_twin_source(t, kernel_source(t)[0]) for t in twins]
    operations = sum(len(re.findall(r"\biv\.\w+\(", part)) for part in parts)
    rows = [f"    {t.name!r}: ({t.name}_intervals, {t.name}_box, {tuple(interval_columns(t))!r}, {tuple(t.shape)!r}),"
            for t in twins]
    parts.append("# kernel -> (its interval twins on a batch and on one box, their input columns, the output shape)\n"
                 "INTERVAL_TWINS = {\n" + "\n".join(rows) + "\n}\n")
    header = (
        f'"""Interval twins of: {summary}\n\n'
        f"Generated by derivations/{script} with SymPy {sp.__version__} from the array kernels' printed statements; "
        f"{operations} interval operations in all.\n"
        f"DO NOT EDIT: regenerate with `python derivations/{script}`.\n"
        '"""\n\n'
        "from ..core import interval_ops as iv\n"
    )
    return header + "\n\n" + "\n\n".join(parts)


@dataclasses.dataclass
class Derivation:
    """What a derivation script produces.

    checks: check name -> bool (exact symbolic results); modules: kernel file name ->
    (module summary, [Kernel | Constant]); tex: the LaTeX fragment (written with the checks
    beside it as JSON, for the report).
    """

    script: str
    checks: dict
    modules: dict
    tex: str

    def sources(self):
        """Kernel file name -> generated Python source."""
        out = {}
        for name, (summary, items) in self.modules.items():
            out[name] = module_source(self.script, summary, items)
            twins = twins_module_source(self.script, summary, items)
            if twins is not None:
                out[name.replace(".py", "_intervals.py")] = twins
        return out

    def write(self, kernels_dir=KERNELS_DIR, tex_dir=TEX_DIR):
        for name, source in self.sources().items():
            write_text(pathlib.Path(kernels_dir) / name, source)
        stem = pathlib.Path(tex_dir) / self.script.replace(".py", "")
        write_text(stem.with_suffix(".tex"), self.tex)
        write_text(stem.with_suffix(".json"), json.dumps({"checks": self.checks}, indent=1, sort_keys=True) + "\n")


def write_text(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


LATEX_NAMES = {
    sp.Symbol("a2x", real=True): "A_{2x}",
    sp.Symbol("a3x", real=True): "A_{3x}",
    sp.Symbol("a3y", real=True): "A_{3y}",
    sp.Symbol("d1", real=True): "d_1",
    sp.Symbol("b3x", real=True): "b_{3x}",
    sp.Symbol("b3y", real=True): "b_{3y}",
}


def latex(expr):
    """sympy.latex with the paper's names for the geometry."""
    return sp.latex(expr, symbol_names=LATEX_NAMES)


# The number each display carries in the report: the paper's equation number where the display is
# (a line of) one of the paper's equations, R1, R2, ... for the report's own, so that "Eq. (4)"
# always means the paper's Eq. (4).
TAGS = {"F1": "1a", "F2": "1b", "F3": "1c", "axis1": "3a", "axis2": "3b", "axis3": "3c", "eq4": "4",
        "eq4-derived": "R1", "detA": "R2", "detA-pose": "R3", "u1": "R3a", "u2": "R3b", "u3": "R3c",
        "slice": "R4", "slice-u2": "R4a", "slice-u3": "R4b", "slice-harmonics": "R4c",
        "dk": "R5", "halfangle": "R6", "a3": "R6a", "conic": "R7", "sensitivity": "R8", "b3-jacobian": "R8a"}
# Leg vectors u_i = (u_ix, u_iy) as symbols: structured displays name them instead of expanding them.
U_X = sp.symbols("u_{1x} u_{2x} u_{3x}")
U_Y = sp.symbols("u_{1y} u_{2y} u_{3y}")


def short_trig(expr, angles):
    """sin(theta_i), cos(theta_i) -> s_i, c_i (the paper's notation) in an expression to print."""
    subs = {}
    for i, t in enumerate(angles, 1):
        subs[sp.sin(t)] = sp.Symbol(f"s_{i}")
        subs[sp.cos(t)] = sp.Symbol(f"c_{i}")
    return expr.subs(subs)


def latex_display(label, body):
    """An equation environment of a LaTeX body (a structured display: named sub-expressions), tagged."""
    return "\\begin{equation}\\label{eq:" + label + "}\\tag{" + TAGS[label] + "}\n" + body + "\n\\end{equation}\n"


def latex_vector(name, components):
    """name = (a, b) as a display body."""
    return f"{name} = \\left(" + ", ".join(latex(c) for c in components) + "\\right)"


def latex_equation(label, lhs, rhs=None):
    """An equation environment tagged with TAGS[label]; `rhs` omitted gives `lhs = 0`."""
    body = latex(lhs) + " = " + (latex(rhs) if rhs is not None else "0")
    return "\\begin{equation}\\label{eq:" + label + "}\\tag{" + TAGS[label] + "}\n" + body + "\n\\end{equation}\n"


def main(derive, argv=None):
    """Command-line entry point shared by the derivation scripts.

    Runs `derive()` (a Derivation), writes its kernels and LaTeX fragment, prints
    the checks and exits 1 when any fails.
    """
    derivation = derive()
    parser = argparse.ArgumentParser(description=f"Run derivations/{derivation.script}.")
    parser.add_argument("--kernels-dir", type=pathlib.Path, default=KERNELS_DIR)
    parser.add_argument("--tex-dir", type=pathlib.Path, default=TEX_DIR)
    args = parser.parse_args(argv)
    derivation.write(args.kernels_dir, args.tex_dir)
    for name, ok in derivation.checks.items():
        print(f"{'PASS' if ok else 'FAIL'}  {name}")
    sys.exit(0 if all(derivation.checks.values()) else 1)
