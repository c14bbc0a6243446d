"""Override scenario and model values by dotted path, for trade studies.

A path names one value of the raw YAML data of a scenario or of the model
files it references; list items are matched by their ``name`` (or, for lists
of unnamed items, by index)::

    duration_s                                  scenario key
    ground_stations.ann-arbor.min_elevation_deg a scenario list item by name
    spacecraft.RAX.mission_year                 a spacecraft entry of the scenario
    spacecraft.RAX.radios.uhf.f_dr              that spacecraft's model (keys the entry lacks)
    spacecraft.RAX.model.battery.capacity_wh    the same, explicitly
    battery.capacity_wh                         every spacecraft model of the scenario

Overrides are applied to loaded YAML dicts (:class:`ScenarioDocs`); the result
is written out as a self-contained scenario plus model files
(:func:`write_docs`) and validated by the scenario loader, so a bad value gives
the usual one-line :class:`~swarmsched.errors.InputError`.  Every spacecraft
gets its own model document, so an override of one spacecraft's model leaves
the other spacecraft sharing that file untouched.  ``ScenarioDocs`` holds
plain dicts only: it pickles, so a sweep case can travel to a Dask worker on
another machine and be written out there.
"""
from __future__ import annotations

import copy
import hashlib
import os
import re
import tempfile
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml
from pydantic import BaseModel

from swarmsched.errors import InputError, Problem
from swarmsched.scenario import load_scenario
from swarmsched.scenario.schema import Scenario, SpacecraftEntry, SpacecraftModel
from swarmsched.scenario.yamlio import read_yaml

__all__ = ["ScenarioDocs", "read_docs", "apply_overrides", "write_docs", "validate_docs",
           "load_overridden", "parse_value", "format_overrides"]


@dataclass
class ScenarioDocs:
    """Raw YAML data of one scenario and of each spacecraft's model.

    Attributes
    ----------
    source : str
        The scenario file the data came from (used in messages only).
    scenario : dict
        The scenario mapping as read.
    models : list of dict
        One model mapping per entry of ``scenario["spacecraft"]`` (same order).
    model_sources : list of str
        The model file each of ``models`` was read from (messages and file names).
    """

    source: str
    scenario: dict
    models: list[dict]
    model_sources: list[str] = field(default_factory=list)

    def copy(self) -> "ScenarioDocs":
        return ScenarioDocs(self.source, copy.deepcopy(self.scenario), copy.deepcopy(self.models),
                            list(self.model_sources))


def read_docs(instance_path: str | Path) -> ScenarioDocs:
    """Read a scenario and its model files as raw dicts, after validating them.

    Raises
    ------
    InputError
        When the scenario (or a model it references) does not load.
    """
    path = Path(instance_path)
    load_scenario(path)  # the unmodified files must be valid; messages then name the real files
    scenario, problems = read_yaml(path)
    if problems:  # pragma: no cover - load_scenario already read it
        raise InputError(problems)
    cache: dict[str, dict] = {}
    models, sources = [], []
    for entry in scenario["spacecraft"]:
        model_path = path.parent / entry["model"]
        key = str(model_path.resolve())
        if key not in cache:
            data, problems = read_yaml(model_path)
            if problems:  # pragma: no cover - load_scenario already read it
                raise InputError(problems)
            cache[key] = data
        models.append(copy.deepcopy(cache[key]))
        sources.append(os.path.normpath(model_path))
    return ScenarioDocs(str(path), scenario, models, sources)


# --------------------------------------------------------------------------- values
_INT = re.compile(r"[+-]?\d+\Z")


def parse_value(text: str) -> Any:
    """A command-line value: an int or float where it looks like a number,
    ``true``/``false``/``null`` as YAML reads them, else the string itself."""
    s = text.strip()
    if _INT.match(s):
        return int(s)
    try:
        return float(s)
    except ValueError:
        pass
    low = s.lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("null", "none", "~"):
        return None
    return s


def format_overrides(overrides: Mapping[str, Any]) -> str:
    """``a=1, b=2`` for messages."""
    return ", ".join(f"{k}={v!r}" if isinstance(v, str) else f"{k}={v}" for k, v in overrides.items())


# --------------------------------------------------------------------------- schema walk
def _inner_model(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model class inside an annotation (Optional[X], list[X], dict[str, X], Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


def _child_class(cls: type[BaseModel] | None, key: str) -> type[BaseModel] | None:
    if cls is None or key not in cls.model_fields:
        return None
    return _inner_model(cls.model_fields[key].annotation)


def _is_list_of_models(cls: type[BaseModel] | None, key: str) -> bool:
    return cls is not None and key in cls.model_fields and typing.get_origin(
        cls.model_fields[key].annotation) is list


@dataclass
class _Target:
    container: Any          # dict or list that holds the value
    key: Any                # key (dict) or index (list)
    model_index: int | None  # spacecraft index when the value is in a model document
    trail: list[str]        # the path parts that led here (for shadowing checks)


class _Miss(Exception):
    """A path part that does not match: ``part`` at ``where`` with ``names`` existing there."""

    def __init__(self, part: str, where: str, names: list[str]):
        self.part, self.where, self.names = part, where, names


def _names_at(node: Any, cls: type[BaseModel] | None) -> list[str]:
    if isinstance(node, dict):
        names = [str(k) for k in node]
        if cls is not None:  # optional fields not written in the file may be set too
            names += [f for f in cls.model_fields if f not in node]
        return list(dict.fromkeys(names))
    if isinstance(node, list):
        named = [str(i["name"]) for i in node if isinstance(i, dict) and "name" in i]
        return named or [str(i) for i in range(len(node))]
    return []


def _step(node: Any, part: str, where: str, cls: type[BaseModel] | None, last: bool):
    """Descend one part: returns (container, key, child)."""
    if isinstance(node, dict):
        if part in node:
            return node, part, node[part]
        # An optional field absent from the file can be set (e.g. a radio's f_dr default 1).
        if last and cls is not None and part in cls.model_fields:
            return node, part, None
        raise _Miss(part, where, _names_at(node, cls))
    if isinstance(node, list):
        for i, item in enumerate(node):
            if isinstance(item, dict) and str(item.get("name")) == part:
                return node, i, item
        if _INT.match(part) and -len(node) <= int(part) < len(node):
            return node, int(part), node[int(part)]
        raise _Miss(part, where, _names_at(node, cls))
    raise _Miss(part, where, [f"nothing ({where} is the value {node!r}, not a mapping or list)"])


def _walk(docs: ScenarioDocs, root: Any, root_cls: type[BaseModel], parts: list[str],
          model_index: int | None, prefix: str) -> _Target:
    node, cls, where = root, root_cls, prefix
    in_list_of_models = False
    for j, part in enumerate(parts):
        last = j == len(parts) - 1
        # Inside a spacecraft entry of the scenario: keys the entry lacks go to its model.
        if cls is SpacecraftEntry and not in_list_of_models and isinstance(node, dict) and model_index is None:
            index = next(i for i, e in enumerate(docs.scenario["spacecraft"]) if e is node)
            if part == "model" and not last:
                return _walk(docs, docs.models[index], SpacecraftModel, parts[j + 1:], index,
                             f"{where}.model")
            if part not in node and part not in SpacecraftEntry.model_fields:
                try:
                    return _walk(docs, docs.models[index], SpacecraftModel, parts[j:], index, where)
                except _Miss as miss:
                    if miss.where == where:  # nothing matched in the model either: list both
                        names = list(dict.fromkeys(_names_at(node, cls) + miss.names))
                        raise _Miss(part, where, names) from None
                    raise
        container, key, child = _step(node, part, where, None if in_list_of_models else cls, last)
        if last:
            return _Target(container, key, model_index, parts)
        where = f"{where}.{part}" if where else part
        if isinstance(node, dict):
            in_list_of_models = _is_list_of_models(cls, part)
            cls = _child_class(cls, part)
        else:
            in_list_of_models = False
        node = child
    raise AssertionError("unreachable")  # pragma: no cover


def _resolve(docs: ScenarioDocs, path: str) -> list[_Target]:
    parts = path.split(".")
    if not path or any(not p for p in parts):
        raise _Miss(path, "", [])
    if parts[0] in docs.scenario or parts[0] in Scenario.model_fields:
        return [_walk(docs, docs.scenario, Scenario, parts, None, "")]
    # A path starting at a model key applies to every spacecraft model that has it.
    targets, first_miss = [], None
    for index, model in enumerate(docs.models):
        try:
            targets.append(_walk(docs, model, SpacecraftModel, parts, index, ""))
        except _Miss as miss:
            first_miss = first_miss or miss
    if targets:
        return targets
    if first_miss is not None and first_miss.where:
        raise first_miss
    model_keys = sorted({k for m in docs.models for k in m} | set(SpacecraftModel.model_fields))
    raise _Miss(parts[0], "", [f"scenario: {', '.join(_names_at(docs.scenario, Scenario))}",
                               f"model: {', '.join(model_keys)}"])


def _shadowed(docs: ScenarioDocs, target: _Target, value: Any) -> None:
    """Keep scenario-level settings that shadow a model value in step with it.

    A spacecraft entry's ``radio_overrides[R].f_dr`` / ``rates_bps`` and its
    ``initial_soc`` win over the model's; an override of the model value is
    meant to change what the scheduler sees, so the shadowing entry changes too.
    """
    if target.model_index is None:
        return
    entry = docs.scenario["spacecraft"][target.model_index]
    trail = target.trail
    if len(trail) == 3 and trail[0] == "radios" and trail[2] in ("f_dr", "rates_bps"):
        radio = target.container.get("name") if isinstance(target.container, dict) else None
        ro = entry.get("radio_overrides") or {}
        if radio in ro and isinstance(ro[radio], dict) and trail[2] in ro[radio]:
            ro[radio][trail[2]] = value
    if trail == ["battery", "initial_soc"] and entry.get("initial_soc") is not None:
        entry["initial_soc"] = value


def apply_overrides(docs: ScenarioDocs, overrides: Mapping[str, Any]) -> ScenarioDocs:
    """A copy of ``docs`` with each ``path: value`` of ``overrides`` set.

    Raises
    ------
    InputError
        For a path that does not match: names the path, the part that did not
        match and the names that exist there.
    """
    out = docs.copy()
    for path, value in overrides.items():
        try:
            targets = _resolve(out, path)
        except _Miss as miss:
            at = f" at {miss.where}" if miss.where else ""
            sep = "; " if miss.names and miss.names[0].startswith("scenario:") else ", "
            names = sep.join(miss.names) or "nothing (an empty list or mapping)"
            raise InputError.one(docs.source, f"override {path}", miss.part,
                                 f"a name that exists{at}: {names}") from None
        for target in targets:
            target.container[target.key] = copy.deepcopy(value)
            _shadowed(out, target, value)
    return out


# --------------------------------------------------------------------------- files
def _dump(data: Any) -> str:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


def write_docs(docs: ScenarioDocs, directory: str | Path) -> Path:
    """Write the scenario and its models into ``directory``; returns the scenario path.

    Identical model documents share one file; the scenario's ``model:`` entries
    point at the written files, so the directory is self-contained.
    """
    directory = Path(directory)
    (directory / "models").mkdir(parents=True, exist_ok=True)
    scenario = copy.deepcopy(docs.scenario)
    for index, (entry, model) in enumerate(zip(scenario["spacecraft"], docs.models)):
        text = _dump(model)
        digest = hashlib.sha1(text.encode()).hexdigest()[:10]
        stem = Path(docs.model_sources[index]).stem if index < len(docs.model_sources) else "model"
        name = f"models/{stem}-{digest}.yaml"
        target = directory / name
        if not target.exists():
            target.write_text(text, encoding="utf-8")
        entry["model"] = name
    _absolute_sources(scenario, Path(docs.source).parent)
    path = directory / (Path(docs.source).stem + ".yaml")
    path.write_text(_dump(scenario), encoding="utf-8")
    return path


def _absolute_sources(scenario: dict, base: Path) -> None:
    """Orbit and station files of a scenario document (``tle_file``, ``omm_file``,
    ``ground_stations_file``) made absolute from ``base``, so a copy elsewhere still finds them."""
    def fix(mapping: Any, key: str) -> None:
        if isinstance(mapping, dict) and isinstance(mapping.get(key), str):
            mapping[key] = os.path.normpath(os.path.abspath(base / mapping[key]))

    fix(scenario, "ground_stations_file")
    for entry in scenario.get("spacecraft") or []:
        for key in ("tle_file", "omm_file"):
            fix(entry.get("orbit") if isinstance(entry, dict) else None, key)


def _relabel(error: InputError, directory: Path, docs: ScenarioDocs, label: str) -> InputError:
    """Name the user's files (and the overrides) instead of the temporary copies."""
    prefix = str(directory)
    problems = []
    for p in error.problems:
        file = p.file
        if file.startswith(prefix):
            rel = Path(file).relative_to(directory)
            original = docs.source if rel.parent == Path(".") else next(
                (s for s in docs.model_sources if rel.stem.rsplit("-", 1)[0] == Path(s).stem), str(rel))
            file = f"{original} ({label})" if label else original
        problems.append(Problem(file, p.field, p.value, p.expected))
    return InputError(problems)


def load_overridden(docs: ScenarioDocs, directory: str | Path, label: str = ""):
    """Write ``docs`` into ``directory`` and load it with the scenario loader.

    Returns ``(scenario_path, Scenario)``.  An invalid value raises the loader's
    InputError, naming the user's file and ``label`` (e.g. the overrides).
    """
    directory = Path(directory)
    path = write_docs(docs, directory)
    try:
        return path, load_scenario(path)
    except InputError as error:
        raise _relabel(error, directory, docs, label) from None


def validate_docs(docs: ScenarioDocs, label: str = "") -> None:
    """Check overridden data with the scenario loader (in a temporary directory)."""
    with tempfile.TemporaryDirectory(prefix="swarmsched-case-") as tmp:
        load_overridden(docs, tmp, label)
