"""The ``[uncertainty]`` section of a case: the distributions of a Monte Carlo study.

Each key names a study field (:data:`rvcomp.case.fields.STUDY_FIELDS`) and
holds a distribution with its parameters in units; ``seed`` and ``samples``
are optional. The section is parsed with the rest of the case file (see
:data:`rvcomp.case.OPTIONAL_SECTIONS`) into an :class:`Uncertainty` in SI;
:mod:`rvcomp.studies.sampling` draws from it.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import CaseError
from ..units import parse_quantity
from .fields import STUDY_FIELDS, resolve_field

__all__ = ["DISTRIBUTIONS", "Distribution", "Uncertainty", "parse_distribution",
           "parse_uncertainty_section"]

#: Distributions and their parameters: name -> (required, optional).
DISTRIBUTIONS = {
    "normal": (("std",), ("mean",)),
    "uniform": (("low", "high"), ()),
    "rayleigh": (("scale",), ()),
    "lognormal": (("sigma",), ("median",)),
}

#: Parameters that must be positive.
_POSITIVE_PARAMETERS = ("std", "scale", "sigma", "median")


@dataclass(frozen=True)
class Distribution:
    """The distribution of one case field (SI).

    Parameters
    ----------
    field : str
        Dotted study field, e.g. ``"entry.angle_of_attack"``.
    kind : str
        ``"normal"`` (``mean``, default the case's value, and ``std``),
        ``"uniform"`` (``low``, ``high``), ``"rayleigh"`` (``scale`` σ: the
        magnitude of a two-dimensional normal vector with standard deviation σ
        per axis, e.g. θ_0 from two independent misalignment components) or
        ``"lognormal"`` (``median``, default the case's value, and ``sigma``,
        the standard deviation of its logarithm: a density scale factor).
    parameters : dict
        The distribution's parameters in the field's SI unit (``sigma`` is
        dimensionless).
    """

    field: str
    kind: str
    parameters: dict


@dataclass(frozen=True)
class Uncertainty:
    """The parsed ``[uncertainty]`` section: distributions, and optional seed and sample count."""

    distributions: tuple = ()
    seed: int | None = None
    samples: int | None = None

    @property
    def fields(self) -> tuple[str, ...]:
        """The dotted study fields that have a distribution, in order."""
        return tuple(d.field for d in self.distributions)


def parse_distribution(field_name: str, spec, source: str | None = None,
                       where: str | None = None) -> Distribution:
    """Parse one distribution, e.g. ``{dist = "rayleigh", scale = "3 deg"}``.

    Parameters
    ----------
    field_name : str
        The case field (section optional, see
        :func:`rvcomp.case.fields.resolve_field`).
    spec : dict
        The inline table: ``dist`` and its parameters with units.
    source : str, optional
        The case file, named in errors.
    where : str, optional
        The key named in errors; default ``uncertainty.<field_name>``.

    Returns
    -------
    Distribution
        With its parameters in the field's SI unit.

    Raises
    ------
    CaseError
        Naming ``uncertainty.<field>[.<parameter>]``.
    """
    where = where or f"uncertainty.{field_name}"
    name = resolve_field(field_name, where, source)
    if not isinstance(spec, dict):
        raise CaseError(where, spec, 'must be an inline table such as {dist = "normal", '
                        'std = "0.01 ft"}', source)
    dist = spec.get("dist")
    if dist not in DISTRIBUTIONS:
        raise CaseError(f"{where}.dist", dist if dist is not None else "(missing)",
                        f"must be one of {', '.join(repr(d) for d in DISTRIBUTIONS)}", source)
    params = _distribution_parameters(dist, spec, STUDY_FIELDS[name], where, source)
    if dist == "uniform" and not params["low"] < params["high"]:
        raise CaseError(f"{where}.high", spec["high"], f"must be above low ({spec['low']})",
                        source)
    return Distribution(name, dist, params)


def _distribution_parameters(dist: str, spec: dict, kind: str, where: str, source) -> dict:
    """The parameters of a ``dist`` distribution in SI, every key checked."""
    required, optional = DISTRIBUTIONS[dist]
    for key in spec:
        if key != "dist" and key not in required + optional:
            raise CaseError(f"{where}.{key}", spec[key],
                            f"is not a parameter of a {dist} distribution; allowed: "
                            f"{', '.join(required + optional)}", source)
    params = {}
    for key in required + optional:
        if key not in spec:
            if key in required:
                raise CaseError(f"{where}.{key}", "(missing)",
                                f"is required for a {dist} distribution", source)
            continue
        unit_kind = "dimensionless" if key == "sigma" else kind
        params[key] = parse_quantity(spec[key], unit_kind, f"{where}.{key}", source)
        if key in _POSITIVE_PARAMETERS and not params[key] > 0:
            raise CaseError(f"{where}.{key}", spec[key], "must be positive", source)
    return params


def parse_uncertainty_section(mapping, source: str | None = None) -> Uncertainty:
    """Parse the ``[uncertainty]`` section of a case file.

    Each key names a case field (``angle_of_attack`` or ``entry.angle_of_attack``,
    see :data:`rvcomp.case.fields.STUDY_FIELDS`) and holds a distribution, e.g.::

        [uncertainty]
        seed = 2024
        samples = 1000
        angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
        misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
        density_scale = {dist = "lognormal", sigma = 0.1}
        "vehicle.static_margin" = {dist = "normal", std = "0.01 ft"}

    Parameters
    ----------
    mapping : dict
        The section as read from TOML.
    source : str, optional
        Where it came from, for messages.

    Returns
    -------
    Uncertainty

    Raises
    ------
    CaseError
        Naming the first bad key.
    """
    if not isinstance(mapping, dict):
        raise CaseError("uncertainty", mapping, "must be a TOML table", source)
    counts = {"seed": None, "samples": None}
    distributions, seen = [], {}
    for key, spec in mapping.items():
        if key in counts:
            counts[key] = _parse_count(key, spec, source)
            continue
        dist = parse_distribution(key, spec, source)
        if dist.field in seen:
            raise CaseError(f"uncertainty.{key}", spec,
                            f"gives {dist.field} a second distribution (also as "
                            f"{seen[dist.field]!r})", source)
        seen[dist.field] = key
        distributions.append(dist)
    return Uncertainty(tuple(distributions), counts["seed"], counts["samples"])


def _parse_count(key: str, value, source) -> int:
    """``seed`` (an integer ≥ 0) or ``samples`` (an integer ≥ 1)."""
    lowest = 1 if key == "samples" else 0
    if not isinstance(value, int) or isinstance(value, bool) or value < lowest:
        raise CaseError(f"uncertainty.{key}", value,
                        "must be a positive integer" if lowest else
                        "must be a non-negative integer", source)
    return value
