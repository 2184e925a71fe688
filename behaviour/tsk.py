"""A small zero-order Takagi–Sugeno–Kang (TSK) fuzzy inference engine, with rule bases as YAML data.

A rule base file (loaded strictly with `dribble.core.configloader.load_file`, schema `RuleBaseFile`) declares
- `inputs`: the crisp inputs it reads and the unit its sets are written in (`deg` inputs are given to the engine
  in rad and converted; `mm` inputs are used as they are);
- `constants` and `parameters`: every number a membership function uses, by name (parameters carry a tuning
  range, constants do not). Membership functions refer to these names only, so tuning changes numbers, never
  structure;
- `sets`: per input, the fuzzy sets (membership functions) by label;
- `outputs`: per output, its consequent levels (zero-order TSK: constants) and its saturation range;
- `rules`: `when` {input: set label} (product t-norm over the antecedents) `then` {output: level}.
- `ordered`: pairs of parameters that must stay in order, `lower` + `min_gap` <= `upper` (e.g. the centre of
  "γ Low" below the centre of "γ High": the labels of Table 1 keep their meaning). Loading, `with_parameters` and
  the DE tuning (a linear constraint, dribble/offline/flc_tuning/de_tuning.py) enforce them.

Inference: firing strength w_r = Π μ(x_i); each output y = Σ w_r c_r / Σ w_r (weighted-average
defuzzification), then clipped to the output's [min, max]. When no rule fires (Σ w_r = 0) the output is
`if_no_rule_fires`.

Membership functions (`kind`, with `args` naming constants or parameters):
- gauss(center, sigma): exp(−½((x − c)/σ)²)
- gauss_complement(center, sigma): 1 − gauss
- sigmoid_rising(center, slope): 1/(1 + exp(−slope (x − c)))   (slope > 0)
- sigmoid_falling(center, slope): 1/(1 + exp(slope (x − c)))   (slope > 0; the authors' `sigmo(x, c, slope)`)
- sigmoid_split(rise_center, rise_slope, split, fall_center, fall_slope): sigmoid_rising below `split`,
  sigmoid_falling from `split` on (a "medium" set made of two sigmoids)
- triangle(left, peak, right), trapezoid(left, left_top, right_top, right)
An argument written "-name" is the negated number (mirror-symmetric sets share one parameter).
Every kind also takes the optional args `from` and `below`: membership is 0 for x < from and for x >= below
(one-sided sets such as "φ negative").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Callable, Literal, Mapping

from dribble.core.configloader import load_file, param
from dribble.core.errors import ConfigError

MFKind = Literal["gauss", "gauss_complement", "sigmoid_rising", "sigmoid_falling", "sigmoid_split",
                 "triangle", "trapezoid"]

_REQUIRED_ARGS: dict[str, tuple[str, ...]] = {
    "gauss": ("center", "sigma"),
    "gauss_complement": ("center", "sigma"),
    "sigmoid_rising": ("center", "slope"),
    "sigmoid_falling": ("center", "slope"),
    "sigmoid_split": ("rise_center", "rise_slope", "split", "fall_center", "fall_slope"),
    "triangle": ("left", "peak", "right"),
    "trapezoid": ("left", "left_top", "right_top", "right"),
}
_OPTIONAL_ARGS = ("from", "below")


@dataclass(frozen=True)
class InputSpec:
    unit: Literal["deg", "mm"] = param(doc="unit the sets of this input are written in")
    doc: str = param()


@dataclass(frozen=True)
class ParameterSpec:
    """A tunable number (Eq. 2 tunes these)."""

    value: float = param()
    lo: float = param(doc="lower end of the tuning range")
    hi: float = param(doc="upper end of the tuning range")
    doc: str = param()

    def validate(self) -> str | None:
        if not self.lo <= self.value <= self.hi:
            return f"value {self.value} outside its tuning range [{self.lo}, {self.hi}]"
        return None


@dataclass(frozen=True)
class MFSpec:
    kind: MFKind = param()
    args: dict[str, str] = param(doc="membership-function argument -> constant or parameter name")


@dataclass(frozen=True)
class OutputSpec:
    levels: dict[str, float] = param(doc="consequent label -> constant (zero-order TSK)")
    min: float = param()
    max: float = param()
    if_no_rule_fires: float = param()
    doc: str = param()

    def validate(self) -> str | None:
        if self.min > self.max:
            return f"min {self.min} > max {self.max}"
        return None


@dataclass(frozen=True)
class RuleSpec:
    when: dict[str, str] = param(doc="input -> set label (all must hold: product)")
    then: dict[str, str] = param(doc="output -> level label")


@dataclass(frozen=True)
class OrderSpec:
    """`lower` + `min_gap` <= `upper` (both parameters, in their own unit)."""

    lower: str = param()
    upper: str = param()
    min_gap: float = param(lo=0.0, doc="in the parameters' unit")
    doc: str = param()


@dataclass(frozen=True)
class RuleBaseFile:
    name: str = param()
    doc: str = param()
    inputs: dict[str, InputSpec] = param()
    constants: dict[str, float] = param()
    parameters: dict[str, ParameterSpec] = param()
    sets: dict[str, dict[str, MFSpec]] = param()
    outputs: dict[str, OutputSpec] = param()
    rules: tuple[RuleSpec, ...] = param()
    ordered: tuple[OrderSpec, ...] = param(doc="parameter pairs that must stay in order (may be empty)")


def _mf_function(kind: str, a: Mapping[str, float]) -> Callable[[float], float]:
    """The membership function of one kind with its numbers bound (a closure, fast to call)."""
    exp = math.exp
    if kind == "gauss":
        c, s = a["center"], a["sigma"]
        k = -0.5 / (s * s)
        f = lambda x: exp(k * (x - c) * (x - c))  # noqa: E731
    elif kind == "gauss_complement":
        c, s = a["center"], a["sigma"]
        k = -0.5 / (s * s)
        f = lambda x: 1.0 - exp(k * (x - c) * (x - c))  # noqa: E731
    elif kind == "sigmoid_rising":
        c, d = a["center"], a["slope"]
        f = lambda x: 1.0 / (1.0 + exp(min(700.0, -d * (x - c))))  # noqa: E731
    elif kind == "sigmoid_falling":
        c, d = a["center"], a["slope"]
        f = lambda x: 1.0 / (1.0 + exp(min(700.0, d * (x - c))))  # noqa: E731
    elif kind == "sigmoid_split":
        rc, rd, sp, fc, fd = a["rise_center"], a["rise_slope"], a["split"], a["fall_center"], a["fall_slope"]

        def f(x: float) -> float:
            if x < sp:
                return 1.0 / (1.0 + exp(min(700.0, -rd * (x - rc))))
            return 1.0 / (1.0 + exp(min(700.0, fd * (x - fc))))
    elif kind == "triangle":
        lft, pk, rgt = a["left"], a["peak"], a["right"]

        def f(x: float) -> float:
            if x <= lft or x >= rgt:
                return 1.0 if x == pk else 0.0
            return (x - lft) / (pk - lft) if x <= pk else (rgt - x) / (rgt - pk)
    elif kind == "trapezoid":
        lft, lt, rt, rgt = a["left"], a["left_top"], a["right_top"], a["right"]

        def f(x: float) -> float:
            if lt <= x <= rt:
                return 1.0
            if x <= lft or x >= rgt:
                return 0.0
            return (x - lft) / (lt - lft) if x < lt else (rgt - x) / (rgt - rt)
    else:  # pragma: no cover - Literal-checked by the loader
        raise ConfigError(f"unknown membership function kind {kind!r}")
    lo, hi = a.get("from"), a.get("below")
    if lo is None and hi is None:
        return f
    lo_v = -math.inf if lo is None else lo
    hi_v = math.inf if hi is None else hi
    return lambda x: f(x) if lo_v <= x < hi_v else 0.0


class RuleBase:
    """A compiled zero-order TSK rule base: `evaluate(inputs)` -> {output: value}."""

    def __init__(self, spec: RuleBaseFile, source: str = "<rule base>"):
        self.spec = spec
        self.source = source
        self.name = spec.name
        self.parameter_names: tuple[str, ...] = tuple(spec.parameters)
        self._compile(dict((k, p.value) for k, p in spec.parameters.items()))

    # -- building ---------------------------------------------------------------------------------------------
    def _err(self, msg: str) -> ConfigError:
        return ConfigError(f"{self.source}: {msg}")

    def _compile(self, values: Mapping[str, float]) -> None:
        spec = self.spec
        clash = set(spec.constants) & set(spec.parameters)
        if clash:
            raise self._err(f"names defined both as constant and parameter: {', '.join(sorted(clash))}")
        numbers = dict(spec.constants)
        numbers.update(values)
        for i, o in enumerate(spec.ordered):
            for end in (o.lower, o.upper):
                if end not in spec.parameters:
                    raise self._err(f"ordered[{i}]: '{end}' is not a parameter")
            if not values[o.lower] + o.min_gap <= values[o.upper]:
                raise self._err(f"ordered[{i}]: {o.lower} = {values[o.lower]:g} must be at least {o.min_gap:g} "
                                f"below {o.upper} = {values[o.upper]:g} ({o.doc})")
        self.input_names = tuple(spec.inputs)
        self._scale = tuple(math.degrees(1.0) if spec.inputs[n].unit == "deg" else 1.0 for n in self.input_names)
        mfs: dict[tuple[str, str], Callable[[float], float]] = {}
        for inp, labels in spec.sets.items():
            if inp not in spec.inputs:
                raise self._err(f"sets.{inp}: not a declared input (inputs: {', '.join(spec.inputs)})")
            for label, mf in labels.items():
                where = f"sets.{inp}.{label}"
                need = _REQUIRED_ARGS[mf.kind]
                missing = [k for k in need if k not in mf.args]
                unknown = [k for k in mf.args if k not in need and k not in _OPTIONAL_ARGS]
                if missing or unknown:
                    raise self._err(f"{where}: {mf.kind} needs args {', '.join(need)} (optional: from, below); "
                                    f"missing: {', '.join(missing) or '-'}; unknown: {', '.join(unknown) or '-'}")
                bound = {}
                for k, name in mf.args.items():
                    sign, ref = (-1.0, name[1:]) if name.startswith("-") else (1.0, name)
                    if ref not in numbers:
                        raise self._err(f"{where}.args.{k}: '{ref}' is neither a constant nor a parameter")
                    bound[k] = sign * float(numbers[ref])
                mfs[(inp, label)] = _mf_function(mf.kind, bound)
        self.output_names = tuple(spec.outputs)
        rules = []
        for i, rule in enumerate(spec.rules):
            ante = []
            for inp, label in rule.when.items():
                if (inp, label) not in mfs:
                    raise self._err(f"rules[{i}].when.{inp}: no set '{label}' for input '{inp}'")
                ante.append((self.input_names.index(inp), mfs[(inp, label)]))
            cons = []
            for out in self.output_names:
                if out not in rule.then:
                    raise self._err(f"rules[{i}].then: no level for output '{out}'")
                lvl = rule.then[out]
                if lvl not in spec.outputs[out].levels:
                    raise self._err(f"rules[{i}].then.{out}: unknown level '{lvl}' "
                                    f"(levels: {', '.join(spec.outputs[out].levels)})")
                cons.append(float(spec.outputs[out].levels[lvl]))
            extra = [o for o in rule.then if o not in spec.outputs]
            if extra:
                raise self._err(f"rules[{i}].then: unknown output(s) {', '.join(extra)}")
            rules.append((tuple(ante), tuple(cons)))
        if not rules:
            raise self._err("rules: at least one rule is needed")
        self._rules = tuple(rules)
        self._limits = tuple((spec.outputs[o].min, spec.outputs[o].max, spec.outputs[o].if_no_rule_fires)
                             for o in self.output_names)

    def with_parameters(self, values: Mapping[str, float]) -> "RuleBase":
        """A copy with some parameters set (unknown names are an error; ranges are not enforced here)."""
        unknown = [k for k in values if k not in self.spec.parameters]
        if unknown:
            raise self._err(f"unknown parameter(s) {', '.join(unknown)} (known: {', '.join(self.parameter_names)})")
        params = dict(self.spec.parameters)
        for k, v in values.items():
            params[k] = replace(params[k], value=float(v))
        new = RuleBase.__new__(RuleBase)
        new.spec = replace(self.spec, parameters=MappingProxyType(params))
        new.source = self.source
        new.name = self.name
        new.parameter_names = self.parameter_names
        new._compile({k: p.value for k, p in params.items()})
        return new

    def parameter_values(self) -> dict[str, float]:
        return {k: p.value for k, p in self.spec.parameters.items()}

    # -- inference --------------------------------------------------------------------------------------------
    def evaluate_tuple(self, x: tuple[float, ...]) -> tuple[float, ...]:
        """Outputs for inputs given in `input_names` order, in internal units (rad, mm)."""
        xs = [v * s for v, s in zip(x, self._scale)]
        n_out = len(self.output_names)
        num = [0.0] * n_out
        den = 0.0
        for ante, cons in self._rules:
            w = 1.0
            for idx, mf in ante:
                w *= mf(xs[idx])
                if w == 0.0:
                    break
            if w == 0.0:
                continue
            den += w
            for j in range(n_out):
                num[j] += w * cons[j]
        out = []
        for j, (lo, hi, none) in enumerate(self._limits):
            y = num[j] / den if den > 0.0 else none
            out.append(lo if y < lo else hi if y > hi else y)
        return tuple(out)

    def evaluate(self, inputs: Mapping[str, float]) -> dict[str, float]:
        """Outputs by name for inputs by name (internal units: rad for `deg` inputs, mm)."""
        missing = [n for n in self.input_names if n not in inputs]
        if missing:
            raise ValueError(f"rule base {self.name}: missing input(s) {', '.join(missing)}")
        return dict(zip(self.output_names, self.evaluate_tuple(tuple(inputs[n] for n in self.input_names))))


def load_rule_base(path: str | Path) -> RuleBase:
    """Load and compile one rule base YAML file (every problem is one ConfigError naming the file)."""
    spec = load_file(RuleBaseFile, path, role="TSK rule base")
    return RuleBase(spec, str(path))
