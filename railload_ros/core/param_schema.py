"""How a parameter is declared, and what its one declaration yields.

A parameter is declared once, as a field of a frozen dataclass (a *record*)::

    wheelbase: float = param("support.wheelbase", "float", "m", "L: ...", positive=True)

The field's metadata holds the parameter's :class:`ParamSpec`.  A field that is itself a
record is declared with :func:`record`: its parameters are named under the record's
prefix, and their descriptions are formatted with the record's words (``"mass of the
{what}"``).  From the records come

* :func:`schema_of`: every :class:`ParamSpec` in field order (the ROS parameter
  descriptors of the nodes and the table of docs/parameters.md are made from these);
* :func:`validated`: each value of a flat ``{"boom.mass": 1270.0, ...}`` mapping checked
  against its spec (type, shape, range), every error naming the parameter and its value;
* :func:`build`: the record filled from the validated values (a ``complex`` field from
  its [u, w] pair).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from functools import lru_cache
from typing import Any, Mapping, get_type_hints

_SPEC = "railload_ros.param"
_RECORD = "railload_ros.record"


class ParameterError(ValueError):
    """A parameter is missing, of the wrong type, or physically impossible."""


@dataclass(frozen=True)
class ParamSpec:
    """What one parameter is.

    Attributes:
        name: dotted ROS parameter name, e.g. ``boom.mass``.
        kind: ``float``, ``int``, ``str`` or ``floatN`` (an array of N doubles).
        unit: SI unit, ``-`` for dimensionless.
        description: one line for the descriptor and the README.
        read_only: machine geometry cannot change while a node runs.
        low, high: allowed closed range of a scalar (None = unbounded).
        positive: must be > 0 (masses, lengths).
        default: taken when a file does not give the parameter (None: it must); only
            for parameters whose absence has one meaning, e.g. friction 0 (none fitted).
    """

    name: str
    kind: str
    unit: str
    description: str
    read_only: bool = True
    low: float | None = None
    high: float | None = None
    positive: bool = False
    default: Any = None


@dataclass(frozen=True)
class _Record:
    prefix: str
    words: Mapping[str, str]
    without: tuple[str, ...]


def param(name: str, kind: str, unit: str, description: str, *, absent: Any = None,
          **spec: Any) -> Any:
    """Declare a record field as the parameter ``name`` (keywords: those of
    :class:`ParamSpec`).  ``absent`` is the field's value in a record declared
    ``without`` it."""
    metadata = {_SPEC: ParamSpec(name, kind, unit, description, **spec)}
    if absent is None:
        return field(metadata=metadata)
    return field(default=absent, metadata=metadata)


def record(prefix: str, *, without: tuple[str, ...] = (), **words: str) -> Any:
    """Declare a record field whose parameters are named ``prefix.<name>``, their
    descriptions formatted with ``words``, leaving out the fields named in ``without``."""
    return field(metadata={_RECORD: _Record(prefix, words, without)})


@lru_cache(maxsize=None)
def _hints(cls: type) -> dict[str, Any]:
    return get_type_hints(cls)


def _declared(cls: type, without: tuple[str, ...] = ()):
    """(field, spec or None, record or None) of each declared field of ``cls``."""
    for item in fields(cls):
        if item.name not in without and (_SPEC in item.metadata or _RECORD in item.metadata):
            yield item, item.metadata.get(_SPEC), item.metadata.get(_RECORD)


@lru_cache(maxsize=None)
def schema_of(cls: type) -> tuple[ParamSpec, ...]:
    """Every parameter declared in the record ``cls`` and the records in it, in order."""
    return tuple(_specs(cls, "", {}, ()))


def _specs(cls: type, prefix: str, words: Mapping[str, str], without: tuple[str, ...]):
    for item, spec, nested in _declared(cls, without):
        if spec is not None:
            yield replace(spec, name=prefix + spec.name,
                          description=spec.description.format(**words) if words
                          else spec.description)
        else:
            yield from _specs(_hints(cls)[item.name], f"{prefix}{nested.prefix}.",
                              nested.words, nested.without)


def build(cls: type, values: Mapping[str, Any], **others: Any) -> Any:
    """The record ``cls`` from validated values by parameter name; ``others`` are its
    fields that are no parameters."""
    return _filled(cls, values, "", (), others)


def _filled(cls: type, values: Mapping[str, Any], prefix: str, without: tuple[str, ...],
            others: Mapping[str, Any]) -> Any:
    hints = _hints(cls)
    given: dict[str, Any] = {}
    for item, spec, nested in _declared(cls, without):
        if spec is None:
            given[item.name] = _filled(hints[item.name], values, f"{prefix}{nested.prefix}.",
                                       nested.without, {})
        elif hints[item.name] is complex:
            u, w = values[prefix + spec.name]
            given[item.name] = complex(u, w)
        else:
            given[item.name] = values[prefix + spec.name]
    return cls(**given, **others)


def validated(schema: tuple[ParamSpec, ...], flat: Mapping[str, Any]) -> dict[str, Any]:
    """Each parameter of ``schema`` from ``flat`` (or its default), checked.

    Raises:
        ParameterError: naming the first offending parameter (schema order) and its value.
    """
    return {spec.name: checked(flat, spec) for spec in schema}


def checked(flat: Mapping[str, Any], spec: ParamSpec) -> Any:
    """The value of ``spec`` in ``flat``, checked and as the core uses it (an array as
    a tuple of floats, a float parameter given as an int as a float)."""
    if spec.name not in flat and spec.default is not None:
        return spec.default
    if spec.name not in flat:
        raise ParameterError(f"parameter '{spec.name}' is missing ({spec.description}, "
                             f"{spec.unit})")
    value = flat[spec.name]
    shown = repr(value)
    if spec.kind.startswith("float") and spec.kind != "float":
        size = int(spec.kind[5:])
        if (not isinstance(value, (list, tuple)) or len(value) != size
                or not all(_is_number(item) for item in value)):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a list of "
                                 f"{size} numbers [{spec.unit}]")
        value = tuple(float(item) for item in value)
        if not all(math.isfinite(item) for item in value):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: must be finite")
        return value
    if spec.kind == "float":
        if not _is_number(value):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a number "
                                 f"[{spec.unit}]")
        value = float(value)
    elif spec.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected an integer")
    elif spec.kind == "str":
        if not isinstance(value, str):
            raise ParameterError(f"parameter '{spec.name}' = {shown}: expected a string")
        return value
    if not math.isfinite(value):
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be finite")
    if spec.positive and value <= 0:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be > 0 [{spec.unit}]")
    if spec.low is not None and value < spec.low:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be >= {spec.low}")
    if spec.high is not None and value > spec.high:
        raise ParameterError(f"parameter '{spec.name}' = {shown}: must be <= {spec.high}")
    return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
