"""How a parameter block is declared, checked and handed to the compiled loop.

Each block is a frozen dataclass whose fields are the YAML keys.  A field states its range once,
``param(default, gt=0, le=5, unit="m/s")``; a choice is a ``Literal[...]`` annotation; ``build`` turns a
config mapping into the dataclass and ``check_fields`` runs the one generic check (type, finiteness,
range, choice), naming key, value and allowed range.  Cross-field checks are explicit ``check(prefix)``
methods of the blocks.

``kernel_type(cls)`` is the NamedTuple the compiled loop reads for a block: its fields are the block's
numeric fields (a choice becomes its position in the Literal, a list a tuple of floats) followed by the
block's properties (its derived gains), so a gain is declared in one place and read by the laws under its
YAML name (``p.ptnftsmc.q1``, ``p.theorem1.b4``).
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import cache
from typing import Any, Literal


class ConfigError(ValueError):
    """A config value outside its allowed range; the message names the key."""


def reject(key: str, value: Any, allowed: str) -> typing.NoReturn:
    raise ConfigError(f"config key '{key}' = {value!r} is not allowed: {allowed}")


def require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        reject(key, value, allowed)


@dataclass(frozen=True)
class Range:
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    finite: bool = True
    symbol: str | None = None  # how the message names the quantity (default: the key's last part)
    why: str = ""

    def ok(self, v: float) -> bool:
        if math.isnan(v) or (self.finite and not math.isfinite(v)):
            return False
        return (
            (self.gt is None or v > self.gt)
            and (self.ge is None or v >= self.ge)
            and (self.lt is None or v < self.lt)
            and (self.le is None or v <= self.le)
        )

    def describe(self, name: str) -> str:
        s = self.symbol or name
        lo = f"{_num(self.gt)} < " if self.gt is not None else (f"{_num(self.ge)} <= " if self.ge is not None else "")
        hi = f" < {_num(self.lt)}" if self.lt is not None else (f" <= {_num(self.le)}" if self.le is not None else "")
        if lo and hi:
            text = f"must satisfy {lo}{s}{hi}"
        elif lo:  # one lower bound reads better as "s > 0"
            op, bound = (">", self.gt) if self.gt is not None else (">=", self.ge)
            text = f"must satisfy {s} {op} {_num(bound)}"
        elif hi:
            text = f"must satisfy {s}{hi}"
        else:
            text = "must be a finite number" if self.finite else "must be a number"
        return text + (f" {self.why}" if self.why else "")


def _num(x: float) -> str:
    return f"{x:g}"


def param(
    default,
    *,
    unit: str = "",
    gt=None,
    ge=None,
    lt=None,
    le=None,
    finite: bool = True,
    symbol: str | None = None,
    why: str = "",
    label: str | None = None,
):
    """A dataclass field with its unit and allowed range (for a list: the range of each element) and, for
    the figures, its axis ``label`` (matplotlib mathtext; the key's name if none)."""
    meta = {"unit": unit, "range": Range(gt, ge, lt, le, finite, symbol, why)}
    return field(default=default, metadata=meta | ({"label": label} if label else {}))


_hints = cache(typing.get_type_hints)


@cache
def choices(cls, name: str) -> tuple[str, ...]:
    """The options of a Literal-annotated field, in declaration order (the kernel's integer codes)."""
    hint = _hints(cls).get(name)
    return typing.get_args(hint) if typing.get_origin(hint) is Literal else ()


def code(cls, name: str, option: str) -> int:
    """Integer code of ``option`` of choice field ``name`` (a compile-time constant for the laws)."""
    return choices(cls, name).index(option)


def _default(f: dataclasses.Field):
    return f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_value(cls, f: dataclasses.Field, v, key: str):
    """Type, finiteness, range or choice of one field value; returns it in the field's Python type."""
    default = _default(f)
    rng: Range = f.metadata.get("range", Range())
    opts = choices(cls, f.name)
    if opts:
        require(isinstance(v, str) and v in opts, key, v, f"must be one of {', '.join(opts)}")
        return v
    if isinstance(default, bool):
        require(isinstance(v, bool), key, v, "must be true or false")
        return v
    if isinstance(default, int):
        require(isinstance(v, int) and not isinstance(v, bool), key, v, "must be an integer")
        require(rng.ok(v), key, v, rng.describe(f.name))
        return v
    if isinstance(default, float):
        require(_is_number(v), key, v, "must be a number")
        require(not rng.finite or math.isfinite(v), key, v, "must be a finite number; " + rng.describe(f.name))
        require(rng.ok(float(v)), key, v, rng.describe(f.name))
        return float(v)
    if isinstance(default, str):
        require(isinstance(v, str), key, v, "must be a string")
        return v
    if isinstance(default, tuple):
        require(
            isinstance(v, (list, tuple)) and len(v) == len(default), key, v, f"must be a list of {len(default)} numbers"
        )
        for i, x in enumerate(v):
            require(_is_number(x), f"{key}[{i}]", x, "must be a number")
            require(not rng.finite or math.isfinite(x), f"{key}[{i}]", x, "must be a finite number")
            require(rng.ok(float(x)), f"{key}[{i}]", x, rng.describe(f.name))
        return tuple(float(x) for x in v)
    raise TypeError(f"{cls.__name__}.{f.name}: no check for {type(default).__name__}")  # pragma: no cover


def build(cls, data: Mapping[str, Any], prefix: str):
    """The dataclass ``cls`` from a mapping: unknown keys, bad types and out-of-range values rejected
    (nested blocks recursively), then the block's own cross-field ``check``."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"config key '{prefix}' must be a mapping, got {data!r}")
    known = {f.name: f for f in fields(cls) if f.init}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ConfigError(
            f"unknown config key '{_join(prefix, unknown[0])}'; allowed keys under "
            f"'{prefix or 'the top level'}': {', '.join(known)}"
        )
    kwargs = {}
    for name, f in known.items():
        if name not in data:
            continue
        key = _join(prefix, name)
        if f.metadata.get("from_cfg"):
            kwargs[name] = f.metadata["from_cfg"](data[name], key)
        elif f.metadata.get("block"):
            kwargs[name] = build(type(_default(f)), data[name], key)
        else:
            kwargs[name] = check_value(cls, f, data[name], key)
    obj = cls(**kwargs)
    if hasattr(obj, "check"):
        obj.check(prefix)
    return obj


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def block(factory):
    """A field holding a nested parameter block."""
    return field(default_factory=factory, metadata={"block": True})


def built(factory, from_cfg):
    """A field holding a block whose class depends on the config (a controller's laws, a path): built by
    ``from_cfg(mapping, key)``; ``factory`` gives the default."""
    return field(default_factory=factory, metadata={"from_cfg": from_cfg})


def to_dict(obj) -> dict:
    """The YAML view of a block (its fields; derived properties are not config)."""
    out = {}
    for f in fields(obj):
        v = getattr(obj, f.name)
        out[f.name] = to_dict(v) if dataclasses.is_dataclass(v) else (list(v) if isinstance(v, tuple) else v)
    return out


def allowed_text(cls, f: dataclasses.Field) -> str:
    """What field ``f`` of block ``cls`` allows, in words (--help): its options, true or false, any text,
    a list of n numbers and their range, or its range."""
    d = _default(f)
    rng: Range = f.metadata.get("range", Range())
    opts = choices(cls, f.name)
    if opts:
        return f"one of {', '.join(opts)}"
    if isinstance(d, bool):
        return "true or false"
    if isinstance(d, str):
        return "any text"
    words = rng.describe(f.name).removeprefix("must satisfy ").removeprefix("must be ")
    if isinstance(d, tuple):
        each = "" if words in ("a finite number", "a number") else f", each {words}"
        return f"a list of {len(d)} numbers{each}"
    return words


def describe(cls, prefix: str, values: Mapping[str, Any] | None = None) -> list[str]:
    """One line per config key of block ``cls``: key, value (``values``' if given: the composed config's,
    else the field's default), unit, allowed values (for --help)."""
    lines = []
    for f in fields(cls):
        d = _default(f)
        if not f.init or dataclasses.is_dataclass(d):
            continue
        v = (values or {}).get(f.name, d)
        unit = f.metadata.get("unit", "")
        lines.append(
            f"  {_join(prefix, f.name):34s} {str(list(v) if isinstance(v, tuple) else v):18s} "
            f"{('[' + unit + ']') if unit else '':12s} {allowed_text(cls, f)}"
        )
    return lines


# --------------------------------------------------------------------------------- kernel types
def _kernel_fields(cls) -> list[str]:
    numeric = [
        f.name
        for f in fields(cls)
        if not f.metadata.get("block") and _kernel_value(cls, f.name, _default(f)) is not None
    ]
    derived = [n for n, v in vars(cls).items() if isinstance(v, property)]
    return numeric + derived


def _kernel_value(cls, name: str, v):
    opts = choices(cls, name)
    if opts:
        return opts.index(v)
    if _hints(cls).get(name) is float:  # one numba type per field, whatever the value
        return float(v)
    if isinstance(v, (bool, int, float)):
        return v
    if isinstance(v, tuple):
        return tuple(float(x) for x in v)
    return None  # free-form strings are not for the compiled loop


_TYPES: dict[type, type] = {}


def kernel_type(cls, module: dict) -> type:
    """The NamedTuple type of block ``cls`` (registered in ``module`` so numba's cache can pickle it)."""
    if cls not in _TYPES:
        name = cls.__name__.removesuffix("Params") + "Kernel"
        T = namedtuple(name, _kernel_fields(cls))
        T.__module__ = module["__name__"]
        module[name] = T
        _TYPES[cls] = T
    return _TYPES[cls]


def kernel_block(obj):
    """The block's values as its kernel NamedTuple (ints stay ints, floats floats, choices their code)."""
    cls = type(obj)
    T = _TYPES[cls]
    return T(*[_kernel_value(cls, n, getattr(obj, n)) for n in T._fields])
