"""The cost file of network design (``COSTS.yaml``) and what a network costs over a period.

::

    providers:
      KSAT:
        integration_usd: 50000     # one-off, when any of its stations is contracted
        monthly_usd: 1500          # defaults for its stations (station values override them)
        per_pass_usd: 0
        max_stations: 3            # optional cap on this provider's stations
    stations:
      Svalbard: {setup_usd: 10000, monthly_usd: 2500, per_satellite_usd: 1000,
                 per_pass_usd: 0, per_minute_usd: 10}
    max_providers: 2               # optional caps on the whole network
    max_stations: 4
    require: [Svalbard]            # stations or providers that must be contracted

Fees [USD]: ``setup_usd`` and ``per_satellite_usd`` (per satellite licensed) once,
``monthly_usd`` per 30 days, ``per_pass_usd`` per pass used and ``per_minute_usd`` per minute
transmitted; a provider's ``integration_usd`` once.  A station's fee is, in order, the cost
file's ``stations`` entry, its catalogue properties, its provider's entry, else 0.

Cost over a period P (:func:`cost_usd`): one-off fees once, monthly fees x P / 30 d, pass and
minute fees as the plan uses them over the horizon H, x P / H.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from swarmsched.errors import InputError
from swarmsched.network.catalogue import FEE_KEYS, Candidate
from swarmsched.scenario.yamlio import read_yaml

__all__ = ["Costs", "load_costs", "MONTH_S", "period_factors"]

#: The month of ``monthly_usd`` [s]: 30 days.
MONTH_S = 30 * 86400.0
_PROVIDER_KEYS = ("integration_usd", "max_stations") + FEE_KEYS
_TOP_KEYS = ("providers", "stations", "max_providers", "max_stations", "require")


@dataclass(frozen=True)
class Costs:
    """Fees per candidate (in catalogue order) and per provider, and the network's caps.

    ``fees[i]`` maps each of :data:`FEE_KEYS` to USD for candidate ``i``;
    ``integration_usd`` provider -> USD; ``provider_max`` provider -> cap on its stations;
    ``max_providers``, ``max_stations`` None where uncapped; ``require`` candidate and
    provider names that must be contracted."""

    providers: tuple
    fees: tuple
    integration_usd: dict
    provider_max: dict = field(default_factory=dict)
    max_providers: int | None = None
    max_stations: int | None = None
    require_stations: tuple = ()
    require_providers: tuple = ()


def _fee(file, at, value) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value >= 0
    if not ok:
        raise InputError.one(file, at, value, "a fee in USD >= 0")
    return float(value)


def _count(file, at, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise InputError.one(file, at, value, "a whole number >= 0")
    return int(value)


def _mapping(file, at, value) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InputError.one(file, at, value, "a mapping of names to fees")
    return value


def _provider_entries(file, data, providers) -> tuple[dict, dict, dict]:
    defaults, integration, caps = {}, {}, {}
    entries = _mapping(file, "providers", data.get("providers"))
    missing = [p for p in providers if p not in entries]
    if missing:
        raise InputError.one(file, f"providers.{missing[0]}", "no entry", "an entry for every provider of the "
                             "catalogue (its integration_usd, 0 if none): missing " + ", ".join(missing))
    for name, entry in entries.items():
        if name not in providers:
            raise InputError.one(file, "providers", name, "a provider of the catalogue (" + ", ".join(sorted(providers)) + ")")
        entry = _mapping(file, f"providers.{name}", entry)
        for key, value in entry.items():
            if key not in _PROVIDER_KEYS:
                raise InputError.one(file, f"providers.{name}.{key}", value, "one of " + ", ".join(_PROVIDER_KEYS))
        integration[name] = _fee(file, f"providers.{name}.integration_usd", entry.get("integration_usd", 0.0))
        if "max_stations" in entry:
            caps[name] = _count(file, f"providers.{name}.max_stations", entry["max_stations"])
        defaults[name] = {k: _fee(file, f"providers.{name}.{k}", entry[k]) for k in FEE_KEYS if k in entry}
    return defaults, integration, caps


def load_costs(path: str | Path, candidates: list[Candidate]) -> Costs:
    """The cost file for ``candidates``.  InputError (one line: file, field, value,
    expected) for a negative fee, an unknown key, provider or station, or a provider of
    the catalogue the file does not price."""
    file = str(path)
    if not Path(path).is_file():
        raise InputError.one(file, "", file, "an existing costs YAML file")
    data, problems = read_yaml(path)
    if problems:
        raise InputError(problems)
    data = _mapping(file, "", data)
    for key in data:
        if key not in _TOP_KEYS:
            raise InputError.one(file, key, data[key], "one of " + ", ".join(_TOP_KEYS))
    providers = tuple(dict.fromkeys(c.provider for c in candidates))
    defaults, integration, caps = _provider_entries(file, data, providers)
    names = {c.name: i for i, c in enumerate(candidates)}
    own = {}
    for name, entry in _mapping(file, "stations", data.get("stations")).items():
        if name not in names:
            raise InputError.one(file, "stations", name, "a station of the catalogue")
        entry = _mapping(file, f"stations.{name}", entry)
        for key, value in entry.items():
            if key not in FEE_KEYS:
                raise InputError.one(file, f"stations.{name}.{key}", value, "one of " + ", ".join(FEE_KEYS))
        own[name] = {k: _fee(file, f"stations.{name}.{k}", v) for k, v in entry.items()}
    fees = []
    for c in candidates:
        merged = {k: 0.0 for k in FEE_KEYS}
        merged.update(defaults.get(c.provider, {}))
        merged.update(c.fees)
        merged.update(own.get(c.name, {}))
        fees.append(merged)
    require = data.get("require") or []
    if not isinstance(require, list):
        raise InputError.one(file, "require", require, "a list of station or provider names")
    for i, name in enumerate(require):
        if not isinstance(name, str):
            raise InputError.one(file, f"require[{i}]", name, "a station or provider name (a string)")
        if name not in names and name not in providers:
            raise InputError.one(file, f"require[{i}]", name, "a station or provider of the catalogue")
    return Costs(providers=providers, fees=tuple(fees), integration_usd=integration, provider_max=caps,
                 max_providers=_count(file, "max_providers", data["max_providers"]) if "max_providers" in data else None,
                 max_stations=_count(file, "max_stations", data["max_stations"]) if "max_stations" in data else None,
                 require_stations=tuple(n for n in require if n in names),
                 require_providers=tuple(n for n in require if n not in names))


def period_factors(period_s: float, horizon_s: float) -> tuple[float, float]:
    """``(months, usage)``: the monthly fees' factor P / 30 d and the usage fees' factor P / H
    (pass and minute fees planned over the horizon H, scaled to the period P)."""
    return float(period_s) / MONTH_S, float(period_s) / float(horizon_s)
