"""Load and validate scenario and model files; every problem becomes one
``FILE: field.path: got VALUE; expected WHAT`` line (no pydantic text)."""
from __future__ import annotations

import difflib
import warnings
from pathlib import Path

from pydantic import ValidationError

from swarmsched.errors import NO_VALUE, InputError, Problem
from swarmsched.scenario import schema as S
from swarmsched.scenario import sources
from swarmsched.scenario.checks import (
    check_model,
    check_scenario,
    check_scenario_models,
)
from swarmsched.scenario.messages import _expected, _path
from swarmsched.scenario.orbit_spec import (
    StaleElementsWarning,
    allow_stale_default,
    check_element_age,
    check_omm,
    check_tle,
)
from swarmsched.scenario.yamlio import read_yaml
from swarmsched.workload import check_workload

__all__ = ["load_scenario", "load_model", "validate_file", "file_kind", "problems_of_model",
           "problems_of_scenario"]


def _translate(file: str, error: ValidationError, raw: dict, prefix: str = "") -> list[Problem]:
    errors = error.errors(include_url=False)

    def at(loc: tuple) -> str:
        return ".".join(x for x in (prefix, _path(loc, raw)) if x)

    # A misspelt required key gives "missing X" plus "unknown Xx": report it once, at the typo.
    missing = {tuple(e["loc"]) for e in errors if e["type"] == "missing"}
    merged: set[tuple] = set()
    problems = []
    for err in errors:
        loc = tuple(err["loc"])
        if err["type"] == "extra_forbidden":
            parent, key = loc[:-1], str(loc[-1])
            siblings = [str(m[-1]) for m in missing if m[:-1] == parent and isinstance(m[-1], str)]
            near = difflib.get_close_matches(key, siblings, n=1, cutoff=0.6)
            if near:
                merged.add(parent + (near[0],))
                problems.append(Problem(file, at(loc), err.get("input"),
                                        f"the required field {near[0]!r} (this key is not in the schema)"))
                continue
        if err["type"] == "missing":
            continue  # added below unless merged with a typo
        problems.append(Problem(file, at(loc), err.get("input"), _expected(err)))
    for err in errors:
        loc = tuple(err["loc"])
        if err["type"] == "missing" and loc not in merged:
            problems.append(Problem(file, at(loc), NO_VALUE, "missing; expected this required field"))
    return problems


def file_kind(data: dict) -> str:
    """'scenario' if the mapping has spacecraft: or start_utc:, else 'model'."""
    return "scenario" if ("spacecraft" in data or "start_utc" in data) else "model"


def _raw(path: str | Path, raw: dict | None) -> tuple[dict | None, list[Problem]]:
    """The file's YAML mapping (read unless given) and the problems reading it."""
    return (raw, []) if raw is not None else read_yaml(path)


def problems_of_model(path: str | Path, raw: dict | None = None) -> tuple[S.SpacecraftModel | None, list[Problem]]:
    file = str(path)
    raw, problems = _raw(path, raw)
    if problems:
        return None, problems
    if file_kind(raw) == "scenario":
        return None, [Problem(file, "", NO_VALUE, "is a scenario file (it has spacecraft/start_utc); "
                                                  "expected a spacecraft model file (models/*.yaml)")]
    try:
        model = S.SpacecraftModel.model_validate(raw)
    except ValidationError as error:
        return None, _translate(file, error, raw)
    problems = check_model(file, model)
    if problems:
        return None, problems
    model._path = file
    return model, []


def problems_of_scenario(path: str | Path, raw: dict | None = None, allow_stale: bool | None = None
                         ) -> tuple[S.Scenario | None, list[Problem]]:
    """``(scenario, problems)``; element sets older than the limit are problems unless
    ``allow_stale`` (default: :func:`~swarmsched.scenario.orbit_spec.allow_stale_default`);
    the warnings of younger stale ones are kept on ``scenario.warnings``."""
    file = str(path)
    raw, problems = _raw(path, raw)
    if problems:
        return None, problems
    try:
        scenario = S.Scenario.model_validate(raw)
    except ValidationError as error:
        # Still check the model files the entries name, so one run reports everything.
        return None, _translate(file, error, raw) + _raw_model_problems(file, raw, Path(path).parent)
    base = Path(path).parent
    problems = resolve_sources(file, scenario, base)
    problems += check_scenario(file, scenario)
    age_problems, warnings = _age_checks(file, scenario, allow_stale_default() if allow_stale is None else allow_stale,
                                         problems)
    problems += age_problems
    models: dict[str, S.SpacecraftModel] = {}
    for sc in scenario.spacecraft:
        target = base / sc.model
        key, missing = _model_target(target)
        if key not in models:
            if missing:
                problems.append(Problem(file, f"spacecraft[{sc.name}].model", sc.model, missing))
                models[key] = None  # type: ignore[assignment]
                continue
            model, model_problems = problems_of_model(target)
            problems += model_problems
            models[key] = model  # type: ignore[assignment]
        model = models[key]
        if model is None:
            continue
        sc._model_path = sc.model
        sc.model = _with_overrides(model, sc.radio_overrides)  # type: ignore[assignment]
    if problems:
        return None, problems
    problems = check_scenario_models(file, scenario)
    if problems:
        return None, problems
    scenario._path = file
    scenario._warnings = warnings
    return scenario, []


def _age_checks(file: str, scenario: S.Scenario, allow_stale: bool, found: list[Problem]
                ) -> tuple[list[Problem], list[str]]:
    """Age of every TLE / OMM at the scenario start, for the orbits without a problem in ``found``."""
    problems: list[Problem] = []
    warnings: list[str] = []
    for sc in scenario.spacecraft:
        o = sc.orbit
        at = f"spacecraft[{sc.name}].orbit"
        if o.from_file:
            at_file = o.from_file.split(": ")[0]
            if any(str(p.file).endswith(at_file) for p in found):
                continue
        if any(p.field.startswith(at) for p in found):
            continue
        try:
            p, w = check_element_age(file, f"{at}.{o.kind}", o, scenario.start_utc, allow_stale)
        except ValueError:      # a TLE sgp4 cannot read: reported by check_scenario
            continue
        problems += p
        warnings += w
    return problems, warnings


def _orbit_file(file: str, at: str, orbit: S.Orbit, base: Path) -> list[Problem]:
    """Fill ``orbit.tle`` / ``orbit.omm`` from its ``tle_file`` / ``omm_file`` record."""
    key = "tle_file" if orbit.tle_file is not None else "omm_file"
    written = getattr(orbit, key)
    inline = [k for k in ("tle", "omm", "elements") if getattr(orbit, k) is not None]
    if orbit.tle_file is not None and orbit.omm_file is not None or inline:
        return [Problem(file, at, ["tle_file", "omm_file"] if not inline else [key] + inline,
                        "exactly one of tle, omm, elements, tle_file, omm_file")]
    target = base / written
    data_file = str(target)
    text, problems = sources.read_text_file(data_file, target)
    if problems:
        return [Problem(file, f"{at}.{key}", written, f"an existing readable file (looked for {target}: "
                        f"{problems[0].expected})")]
    if key == "tle_file":
        records, problems = sources.read_tle_text(data_file, text)
    else:
        kind = sources.OMM_SUFFIXES.get(target.suffix.lower())
        if kind is None:
            return [Problem(file, f"{at}.omm_file", written, "a file name ending in .json, .csv or .xml (CelesTrak OMM)")]
        records, problems = sources.read_omm_records(data_file, text, kind)
    if problems:
        return problems
    record, problems = sources.select_record(file, f"{at}.satellite", data_file, records, orbit.satellite)
    if record is None:
        return problems
    if key == "tle_file":
        orbit.tle = record.lines
        label = record.name or record.catalogue
        problems = check_tle(data_file, f"line {record.line_no} ({label})", [record.line1, record.line2])
    else:
        label = record.get("OBJECT_NAME") or record.get("NORAD_CAT_ID")
        try:
            orbit.omm = S.Omm.model_validate(record)
        except ValidationError as error:
            return _translate(data_file, error, record, prefix=f"{label}")
        problems = check_omm(data_file, str(label), orbit.omm)
    setattr(orbit, key, None)
    orbit.satellite = None
    orbit._from_file = f"{written}: {label}"
    return problems


def resolve_sources(file: str, scenario: S.Scenario, base: Path) -> list[Problem]:
    """Read the orbit and station files a scenario names (relative to ``base``, its folder).

    Afterwards each such orbit carries its ``tle`` or ``omm`` (``orbit.from_file`` says
    where it came from) and the CSV stations follow ``ground_stations``.
    """
    problems: list[Problem] = []
    for sc in scenario.spacecraft:
        o = sc.orbit
        at = f"spacecraft[{sc.name}].orbit"
        if o.tle_file is not None or o.omm_file is not None:
            problems += _orbit_file(file, at, o, base)
        elif o.satellite is not None:
            problems.append(Problem(file, f"{at}.satellite", o.satellite, "tle_file or omm_file to pick it from"))
    if scenario.ground_stations_file is not None:
        target = base / scenario.ground_stations_file
        stations, csv_problems = sources.read_stations_csv(str(target), target)
        if csv_problems and not target.is_file():
            csv_problems = [Problem(file, "ground_stations_file", scenario.ground_stations_file,
                                    f"an existing stations CSV file (looked for {target})")]
        problems += csv_problems
        scenario.ground_stations = list(scenario.ground_stations) + stations
    return problems


def _model_target(target: Path) -> tuple[str, str]:
    """``(key, problem)`` of a model path: its resolved path, and what is wrong with it ('' if nothing)."""
    try:
        return str(target.resolve(strict=True)), ("" if target.is_file() else
                                                 f"a model file (looked for {target}: this is not a file)")
    except FileNotFoundError:
        return str(target.absolute()), f"an existing model file (looked for {target})"
    except (RuntimeError, OSError) as error:   # a symlink loop: RuntimeError before Python 3.13
        why = getattr(error, "strerror", None) or "a symlink loop"
        return str(target.absolute()), f"a readable model file (looked for {target}: {why})"


def _raw_model_problems(file: str, raw: dict, base: Path) -> list[Problem]:
    """Problems of the model files named by a scenario that did not validate itself."""
    problems: list[Problem] = []
    seen: set[str] = set()
    entries = raw.get("spacecraft")
    for i, entry in enumerate(entries if isinstance(entries, list) else []):
        model = entry.get("model") if isinstance(entry, dict) else None
        if not isinstance(model, str):
            continue
        target = base / model
        key, missing = _model_target(target)
        if key in seen:
            continue
        seen.add(key)
        if missing:
            problems.append(Problem(file, _path(("spacecraft", i, "model"), raw), model, missing))
        else:
            problems += problems_of_model(target)[1]
    return problems


def _with_overrides(model: S.SpacecraftModel, overrides: dict) -> S.SpacecraftModel:
    """The model with per-radio overrides applied (a copy when there are any)."""
    if not overrides:
        return model
    radios = []
    for r in model.radios:
        o = overrides.get(r.name)
        if o is not None:
            r = r.model_copy(update={k: v for k, v in o.model_dump().items() if v is not None})
        radios.append(r)
    copy = model.model_copy(update={"radios": radios})
    copy._path = model.path
    return copy


def load_model(path: str | Path) -> S.SpacecraftModel:
    """Load and validate a spacecraft model file; raises InputError with all problems."""
    model, problems = problems_of_model(path)
    if problems:
        raise InputError(problems)
    return model  # type: ignore[return-value]


def load_scenario(path: str | Path, allow_stale: bool | None = None) -> S.Scenario:
    """Load a scenario and the files it references (paths relative to the scenario file).

    Orbits may come from a TLE / 3LE or OMM file and stations from a CSV
    (:mod:`swarmsched.scenario.sources`).  A TLE / OMM more than
    :data:`~swarmsched.scenario.orbit_spec.ELEMENT_SET_MAX_AGE_DAYS` from the start is refused
    unless ``allow_stale`` (default: the ``SWARMSCHED_ALLOW_STALE`` environment variable);
    one older than ``ELEMENT_SET_WARN_AGE_DAYS`` gives a :class:`StaleElementsWarning`.

    ``scenario.spacecraft[i].model`` is the loaded :class:`SpacecraftModel` (with that
    spacecraft's ``radio_overrides`` applied); ``.model_path`` keeps the path as written.
    Raises InputError carrying every problem found.
    """
    scenario, problems = problems_of_scenario(path, allow_stale=allow_stale)
    if problems:
        raise InputError(problems)
    for text in scenario.warnings:
        warnings.warn(text, StaleElementsWarning, stacklevel=2)
    return scenario  # type: ignore[return-value]


def validate_file(path: str | Path) -> tuple[str, list[Problem]]:
    """Decide the kind of a file and validate it: ``(kind, problems)``."""
    raw, problems = read_yaml(path)
    if problems:
        return "unknown", problems
    kind = file_kind(raw)
    check = problems_of_scenario if kind == "scenario" else problems_of_model
    loaded, problems = check(path, raw)
    for text in getattr(loaded, "warnings", None) or []:
        warnings.warn(text, StaleElementsWarning, stacklevel=2)
    if kind == "scenario" and not problems:
        problems = _workload_problems(loaded)
    if kind == "scenario" and not problems:
        problems = _propagation_problems(loaded)
    return kind, problems


def _propagation_problems(scenario: S.Scenario) -> list[Problem]:
    """A coarse propagation of every satellite over the file's horizon (>= 60 s samples)."""
    from swarmsched.geometry.precompute import check_propagation

    return check_propagation(scenario, coarse=True)


def _workload_problems(scenario: S.Scenario) -> list[Problem]:
    """The work estimate of the file's own horizon (a command's --horizon may still shorten it)."""
    try:
        check_workload(scenario)
    except InputError as error:
        return error.problems
    return []
