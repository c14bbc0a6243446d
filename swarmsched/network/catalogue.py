"""Candidate ground stations for network design: a GeoJSON catalogue or a stations CSV.

A catalogue is a GeoJSON ``FeatureCollection`` of ``Point`` features, coordinates
``[lon_deg, lat_deg]`` or ``[lon_deg, lat_deg, alt_m]``; each feature's properties are the
scenario's station keys (``name``, ``min_elevation_deg``, ``radios``, ``fixed_rate_bps``,
``rx_gain_dbi``, ``system_noise_temperature_k`` and their per-radio forms, ``availability``,
``source``) plus ``provider``, ``antennas`` (how many satellites it can serve at once,
default 1) and the station's fees (:data:`swarmsched.network.costs.FEE_KEYS`).

gsopt's station lists (``sisl/ground-station-optimizer``, ``data/groundstations/*.json``:
``name``, ``provider``, ``frequency_bands``) load as they are:

* ``frequency_bands`` pick the spacecraft radios whose ``band`` is one of them (case
  ignored) where ``radios`` is not given;
* ``elevation_min`` is the mask where ``min_elevation_deg`` is not given; with neither the
  mask is :data:`DEFAULT_MASK_DEG` (gsopt's scenario generator's default);
* a station with no fixed rate and no link-budget terms receives each of its radios at the
  radio's highest rate (gsopt: data per pass = min(station rate, satellite rate)), or at
  ``min(datarate, highest rate)`` where gsopt's ``datarate`` [bit/s] is given;
* gsopt's cost keys (``setup_cost``, ``monthly_cost``, ``per_satellite_license_cost``,
  ``cost_per_pass``, ``cost_per_minute``) are read as the fees of the same meaning.

A stations CSV (the scenario's ``ground_stations_file`` format) gives candidates without a
provider; each is then its own provider, named after the station.

Every problem is an :class:`~swarmsched.errors.InputError` naming the file, the feature, the
field, the value and what was expected.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import ValidationError

from swarmsched.errors import InputError, Problem
from swarmsched.scenario.schema import GroundStation, Scenario
from swarmsched.scenario.sources import read_stations_csv

__all__ = ["Candidate", "load_catalogue", "DEFAULT_MASK_DEG", "FEE_KEYS", "GSOPT_FEE_KEYS", "antenna_name",
           "MAX_CATALOGUE_BYTES"]

#: Elevation mask [deg] of a catalogue station that gives none (gsopt's ScenarioGenerator
#: ``_provider_elevation_min`` default).
DEFAULT_MASK_DEG = 10.0
#: Largest catalogue file read [bytes]: about 30,000 GeoJSON stations, far beyond any
#: provider list (gsopt's hold tens); a larger file is refused before it is parsed.
MAX_CATALOGUE_BYTES = 16 * 1024 * 1024
#: The fees a station or provider can carry [USD]: one-off set-up, per 30 days, per
#: satellite licensed (one-off), per pass used, per minute transmitted.
FEE_KEYS = ("setup_usd", "monthly_usd", "per_satellite_usd", "per_pass_usd", "per_minute_usd")
#: gsopt's property names for the same fees.
GSOPT_FEE_KEYS = {"setup_cost": "setup_usd", "monthly_cost": "monthly_usd",
                  "per_satellite_license_cost": "per_satellite_usd", "cost_per_pass": "per_pass_usd",
                  "cost_per_minute": "per_minute_usd"}
#: Properties of a feature that are not station keys.
_NETWORK_KEYS = {"provider", "antennas", "frequency_bands", "elevation_min", "datarate", "id", "provider_id"}


@dataclass(frozen=True)
class Candidate:
    """One station a network may contract: its scenario station, provider, antenna count
    and the fees its catalogue entry gives (USD; the costs file may override them)."""

    station: GroundStation
    provider: str
    antennas: int = 1
    fees: dict = field(default_factory=dict)
    where: str = ""          # "features[i] (name)" or "row N (name)", for messages

    @property
    def name(self) -> str:
        return self.station.name

    def antenna_stations(self) -> list[GroundStation]:
        """The scenario stations of its antennas: the station, then copies named
        :func:`antenna_name` (each serves one satellite at a time)."""
        return [self.station] + [self.station.model_copy(update={"name": antenna_name(self.name, i)})
                                 for i in range(2, self.antennas + 1)]


def antenna_name(station: str, i: int) -> str:
    """The scenario name of antenna ``i`` (2, 3, ...) of ``station``."""
    return f"{station}#{i}"


def _radios(scenario: Scenario) -> dict:
    """name -> Radio of every spacecraft radio of the scenario."""
    return {r.name: r for sc in scenario.spacecraft for r in sc.model.radios}


def _number(file, where, key, value, lo=None, integer=False):
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    ok = ok and (lo is None or value >= lo) and (not integer or float(value).is_integer())
    if not ok:
        raise InputError.one(file, f"{where}.{key}", value,
                             ("a whole number" if integer else "a finite number") + (f" >= {lo:g}" if lo is not None else ""))
    return int(value) if integer else float(value)


def _feature_station(file: str, i: int, feature, radios: dict) -> Candidate:
    """The candidate of GeoJSON feature ``i``."""
    where = f"features[{i}]"
    if not isinstance(feature, dict) or feature.get("type") != "Feature":
        raise InputError.one(file, where, feature if not isinstance(feature, dict) else feature.get("type"),
                             "a GeoJSON Feature")
    props = feature.get("properties") or {}
    if not isinstance(props, dict):
        raise InputError.one(file, f"{where}.properties", props, "a mapping of station keys")
    name = props.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError.one(file, f"{where}.properties.name", name, "the station's name (a non-empty string)")
    where = f"{where} ({name})"
    geom = feature.get("geometry")
    coords = geom.get("coordinates") if isinstance(geom, dict) else None
    if not isinstance(geom, dict) or geom.get("type") != "Point" or not isinstance(coords, list) \
            or len(coords) not in (2, 3):
        raise InputError.one(file, f"{where}.geometry.coordinates", coords,
                             "a GeoJSON Point [lon_deg, lat_deg] or [lon_deg, lat_deg, alt_m]")
    lon, lat = (_number(file, where, f"geometry.coordinates[{j}]", coords[j]) for j in (0, 1))
    if not -180.0 <= lon <= 360.0:
        raise InputError.one(file, f"{where}.geometry.coordinates[0]", lon, "a longitude [deg] in [-180, 360]")
    if not -90.0 <= lat <= 90.0:
        raise InputError.one(file, f"{where}.geometry.coordinates[1]", lat,
                             "a latitude [deg] in [-90, 90] (GeoJSON order is [lon_deg, lat_deg])")
    alt = _number(file, where, "geometry.coordinates[2]", coords[2]) if len(coords) == 3 else 0.0
    provider = props.get("provider")
    if not isinstance(provider, str) or not provider.strip():
        raise InputError.one(file, f"{where}.properties.provider", provider, "the provider's name (a string)")
    entry = {k: v for k, v in props.items() if k not in _NETWORK_KEYS and k not in FEE_KEYS
             and k not in GSOPT_FEE_KEYS}
    entry.update(lat_deg=lat, lon_deg=lon, altitude_m=alt)
    if "min_elevation_deg" not in entry:
        entry["min_elevation_deg"] = props.get("elevation_min", DEFAULT_MASK_DEG)
    if "radios" not in entry:
        bands = props.get("frequency_bands")
        if not isinstance(bands, list) or not all(isinstance(b, str) for b in bands):
            raise InputError.one(file, f"{where}.properties.radios", None,
                                 "the spacecraft radios it receives (radios) or its frequency_bands")
        wanted = {b.strip().lower() for b in bands}
        entry["radios"] = [r.name for r in radios.values() if (r.band or "").strip().lower() in wanted]
        if not entry["radios"]:
            raise InputError.one(file, f"{where}.properties.frequency_bands", bands,
                                 "a band of the spacecraft's radios (" + ", ".join(
                                     sorted({f"{r.band} ({r.name})" for r in radios.values() if r.band})) + ")")
    fees = {}
    for key, value in props.items():
        fee = GSOPT_FEE_KEYS.get(key, key if key in FEE_KEYS else None)
        if fee is not None:
            fees[fee] = _number(file, where, f"properties.{key}", value, lo=0.0)
    antennas = _number(file, where, "properties.antennas", props.get("antennas", 1), lo=1, integer=True)
    station = _validated(file, where, entry)
    station = _with_rates(file, where, station, radios, props.get("datarate"))
    return Candidate(station=station, provider=provider.strip(), antennas=antennas, fees=fees, where=where)


def _validated(file: str, where: str, entry: dict) -> GroundStation:
    try:
        return GroundStation.model_validate(entry)
    except ValidationError as error:
        err = error.errors(include_url=False)[0]
        loc = ".".join(map(str, err["loc"]))
        raise InputError.one(file, f"{where}.properties.{loc}", err.get("input"), err["msg"]) from None


def _with_rates(file: str, where: str, st: GroundStation, radios: dict, datarate) -> GroundStation:
    """The station with a fixed rate for each radio it lists that has neither a fixed rate nor
    the station's link-budget terms; refused when it receives no radio of the spacecraft."""
    common = [r for r in st.radios if r in radios]
    if not common:
        raise InputError.one(file, f"{where}.properties.radios", st.radios,
                             "a radio of the spacecraft (" + ", ".join(sorted(radios)) + ")")
    unknown = [r for r in st.radios if r not in radios]
    if unknown:
        raise InputError.one(file, f"{where}.properties.radios", unknown[0],
                             "a radio of the spacecraft (" + ", ".join(sorted(radios)) + ")")
    if datarate is not None:
        datarate = _number(file, where, "properties.datarate", datarate, lo=0.0)
    rates = dict(st.fixed_rate_bps)
    for r in common:
        budget = st.rx_gain_for(r) is not None and st.noise_temperature_for(r) is not None
        if r not in rates and not budget:
            top = radios[r].max_rate_bps
            rates[r] = min(datarate, top) if datarate else top
    return st.model_copy(update={"fixed_rate_bps": rates}) if rates != st.fixed_rate_bps else st


def _geojson(path: Path, radios: dict) -> list[Candidate]:
    file = str(path)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError.one(file, "", "missing", "an existing GeoJSON catalogue or stations CSV") from None
    except UnicodeDecodeError:
        raise InputError.one(file, "", "not UTF-8 text", "a GeoJSON FeatureCollection (UTF-8 JSON text)") from None
    except (OSError, ValueError) as error:
        raise InputError.one(file, "", str(error)[:60], "a GeoJSON FeatureCollection") from None
    if not isinstance(doc, dict) or doc.get("type") != "FeatureCollection" or not isinstance(doc.get("features"), list):
        raise InputError.one(file, "type", doc.get("type") if isinstance(doc, dict) else doc,
                             "a GeoJSON FeatureCollection with a features list")
    return [_feature_station(file, i, f, radios) for i, f in enumerate(doc["features"])]


def _csv(path: Path, radios: dict) -> list[Candidate]:
    stations, problems = read_stations_csv(str(path), path)
    if problems:
        raise InputError(problems)
    out = []
    for st in stations:
        where = st.origin[1] if st.origin else st.name
        out.append(Candidate(station=_with_rates(str(path), where, st, radios, None), provider=st.name, where=where))
    return out


def load_catalogue(path: str | Path, scenario: Scenario) -> list[Candidate]:
    """The candidate stations of a catalogue (``.geojson`` / ``.json`` or ``.csv``) for
    ``scenario``: names unique among themselves and the scenario's own (owned) stations, and
    every candidate receiving some radio of the spacecraft."""
    path = Path(path)
    radios = _radios(scenario)
    if not path.is_file():
        raise InputError.one(str(path), "", str(path), "an existing GeoJSON catalogue (.geojson) or stations CSV")
    size = path.stat().st_size
    if size > MAX_CATALOGUE_BYTES:
        raise InputError.one(str(path), "", f"{size / 2**20:.1f} MB",
                             f"a catalogue of at most {MAX_CATALOGUE_BYTES // 2**20} MB")
    cands = _csv(path, radios) if path.suffix.lower() == ".csv" else _geojson(path, radios)
    if not cands:
        raise InputError.one(str(path), "features", [], "at least one candidate station")
    seen = {st.name: "the scenario's stations" for st in scenario.ground_stations}
    for c in cands:
        names = [c.name] + [antenna_name(c.name, i) for i in range(2, c.antennas + 1)]
        for n in names:
            if n in seen:
                raise InputError(Problem(str(path), f"{c.where}.name", n,
                                         f"a name not already used (also in {seen[n]})"))
            seen[n] = c.where
    return cands
