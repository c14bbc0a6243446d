"""Output files and folders: written whole or not at all.

The ``--out`` rule, the same for every command: a command that writes one file takes a
file (its folder must exist), a command that writes several takes a folder (its parent
must exist; the folder is created).  Both are checked before any work starts: the place
must be writable, and a folder that already holds files is refused unless ``--force``,
which replaces it as a whole.

Every file goes to a temporary file beside its target and is renamed over it; a run's
folder is written as a temporary folder beside it and renamed into place
(:func:`run_folder`), so a crash, a kill or a full disk never leaves a half-written
output or a mix of two runs (docs/architecture.md Sec. 4).  Temporary files carry the id of the
process that made them; those of processes no longer alive are removed by the next run
into the same place.  :func:`run_identity` is what a run records about itself
(``summary.json``, sweep journals) so that a resumed run never mixes two runs' rows.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

from swarmsched import __version__
from swarmsched.errors import NO_VALUE, InputError, Problem

__all__ = ["write_atomic", "save_figure", "check_output_path", "check_output_dir", "run_folder",
           "clean_stale", "run_identity", "input_files", "named", "output_lock", "through_links", "identity_difference", "resume_or_refuse", "OUTPUT_ERRNOS"]

#: errno values of a failed write that is the machine's state, not a bug: one line, exit 1
#: (EFBIG: a file-size limit, ``ulimit -f``).
OUTPUT_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EIO, errno.EFBIG)

_STALE = re.compile(r"^\.(?P<name>.+)\.tmp(?P<pid>\d+)\.")


def _tmp_prefix(name: str) -> str:
    return f".{name}.tmp{os.getpid()}."


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(folder: str | Path, name: str | None = None) -> list[Path]:
    """Remove temporary files and folders left in ``folder`` by killed runs (their process is gone).

    Only names made by this module (``.NAME.tmpPID.*``), for ``name`` only when given.
    Returns what was removed.
    """
    removed = []
    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return removed
    for entry in entries:
        m = _STALE.match(entry.name)
        if m is None or (name is not None and m.group("name") != name) or _alive(int(m.group("pid"))):
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            entry.unlink(missing_ok=True)
        removed.append(entry)
    return removed


def write_atomic(path: str | Path, data: str | bytes | None = None,
                 writer: Callable[[str], None] | None = None, *, make_parents: bool = False) -> None:
    """Write ``data``, or call ``writer(tmp_path)``, into a temp file beside ``path``; rename it over ``path``.

    Parameters
    ----------
    path : str or Path
        The file to create or replace.
    data : str or bytes, optional
        The whole content (text or bytes).
    writer : callable, optional
        ``writer(tmp_path)`` writes the content itself (``DataFrame.to_parquet``,
        ``Figure.savefig``); used when ``data`` is None.
    make_parents : bool
        Create missing parent directories first.
    """
    path = through_links(path)
    if make_parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    # keep the suffix: writers such as savefig and to_parquet read the format from it
    clean_stale(path.parent if str(path.parent) else ".", path.name)
    fd, tmp = tempfile.mkstemp(prefix=_tmp_prefix(path.name), suffix=path.suffix or ".tmp",
                               dir=str(path.parent) if str(path.parent) else ".")
    try:
        if writer is not None:
            os.close(fd)
            writer(tmp)
        else:
            mode = "wb" if isinstance(data, bytes) else "w"
            with os.fdopen(fd, mode, **({} if mode == "wb" else {"newline": ""})) as fh:
                fh.write(data if data is not None else "")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)   # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    except BaseException as error:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(error, OSError) and not error.filename:
            raise named(error, path) from error
        raise


def named(error: OSError, path: str | Path) -> OSError:
    """The same OSError with the file it was writing (a failed ``write`` names none)."""
    return type(error)(error.errno, error.strerror, str(path))


def save_figure(fig, path: str | Path, *, close: bool = True, **savefig_kwargs) -> None:
    """Save a matplotlib figure atomically; the format follows the suffix (default PNG)."""
    path = Path(path)
    fmt = (path.suffix.lstrip(".").lower() or "png").replace("jpg", "jpeg")
    try:
        write_atomic(path, writer=lambda tmp: fig.savefig(tmp, format=fmt, **savefig_kwargs))
    finally:
        if close:
            import matplotlib.pyplot as plt

            plt.close(fig)


def through_links(path: str | Path) -> Path:
    """The place a path writes to: a symlink's final target (written through, the link kept)."""
    path = Path(path)
    return Path(os.path.realpath(path)) if path.is_symlink() else path


#: Lock files this process holds (:func:`output_lock` is re-entrant within a process).
_HELD: set[str] = set()


def lock_path(path: str | Path) -> Path:
    """The lock file of an output, ``.NAME.lock`` beside its (link-resolved) target."""
    target = through_links(path)
    return target.parent / f".{target.name}.lock"


@contextlib.contextmanager
def output_lock(option: str, path: str | Path) -> Iterator[Path]:
    """Hold the advisory lock of output ``path`` (``fcntl.flock`` on :func:`lock_path`).

    A second run into the same output is refused in one line while the first holds it.  The
    kernel drops the lock of a process that dies, so the file a killed run leaves is no lock
    at all; the holder removes it when done.  The lock file is checked to be the one on disk
    after locking (another holder may have removed it meanwhile), so two runs never both
    hold it.
    """
    lock = lock_path(path)
    if str(lock) in _HELD:       # this process holds it already (a command, then its run folder)
        yield lock
        return
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as error:
            raise InputError.one(option, "", str(path), f"a writable place ({lock.parent}: {error.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "?"
            os.close(fd)
            raise InputError.one(option, "", str(path), f"an output no other run is writing (process {holder} "
                                 f"holds {lock.name}; wait for it to finish, or choose another {option})") from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    _HELD.add(str(lock))
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield lock
    finally:
        _HELD.discard(str(lock))
        with contextlib.suppress(OSError):
            os.unlink(lock)
        os.close(fd)


def _probe_writable(option: str, shown: str, folder: Path) -> None:
    """Create and remove a file in ``folder``: the one test that also holds for root and read-only mounts."""
    try:
        fd, probe = tempfile.mkstemp(prefix=_tmp_prefix("probe"), dir=str(folder))
        os.close(fd)
        os.unlink(probe)
    except OSError as error:
        raise InputError.one(option, "", shown, f"a writable place ({folder}: {error.strerror})") from None


def check_output_path(option: str, path: str | Path) -> Path:
    """Refuse an output file whose folder does not exist or is not writable, or that is a folder.

    Called before any work is done.  A symlink is written through to its target.
    """
    path = through_links(path)
    parent = path.parent.resolve()
    if not parent.is_dir():
        raise InputError.one(option, "", str(path), f"a file in an existing directory ({parent} does not exist)")
    if path.is_dir():
        raise InputError.one(option, "", str(path), "a file name (this is a folder)")
    _probe_writable(option, str(path), parent)
    return path


def _used(path: Path) -> list[str]:
    return sorted(p.name for p in path.iterdir() if not _STALE.match(p.name))


def check_output_dir(option: str, path: str | Path, force: bool = False) -> Path:
    """Refuse an output folder that cannot be created or written, or that holds files (unless ``force``).

    Called before any work is done.  The parent must exist; the folder itself is made
    by :func:`run_folder`.  A symlink is written through to its target (the link is kept).
    """
    path = through_links(path)
    parent = path.resolve().parent
    if path.exists() and not path.is_dir():
        raise InputError.one(option, "", str(path), "a folder (or a path to create); this is a file")
    if not parent.is_dir():
        raise InputError.one(option, "", str(path), f"a folder in an existing directory ({parent} does not exist)")
    _probe_writable(option, str(path), parent)
    if path.is_dir() and not force:
        used = _used(path)
        if used:
            raise InputError.one(option, "", str(path),
                                 f"a new or empty folder (it holds {len(used)} files, e.g. {used[0]}); "
                                 "--force replaces it as a whole")
    return path


@contextlib.contextmanager
def run_folder(path: str | Path, force: bool = False, option: str = "--out") -> Iterator[Path]:
    """Yield a temporary folder beside ``path``; on success it replaces ``path`` as a whole.

    On any exception (a failed write, a full disk, Ctrl-C) the temporary folder is removed and
    ``path`` is left as it was.  A used ``path`` is refused unless ``force``.
    """
    with output_lock(option, path):
        path = check_output_dir(option, path, force)
        parent = path.resolve().parent
        clean_stale(parent, path.name)
        tmp = Path(tempfile.mkdtemp(prefix=_tmp_prefix(path.name), dir=str(parent)))
        yield from _fill_and_rename(tmp, path, parent)


def _fill_and_rename(tmp: Path, path: Path, parent: Path) -> Iterator[Path]:
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)   # mkdtemp makes 0700; give the folder the usual mode
        if path.exists():
            old = Path(tempfile.mkdtemp(prefix=_tmp_prefix(path.name), dir=str(parent)))
            os.rename(path, old / "old")
            os.rename(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, path)
    except BaseException as error:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(error, OSError) and error.filename and str(error.filename).startswith(str(tmp)):
            raise named(error, str(path) + str(error.filename)[len(str(tmp)):]) from error   # the final name
        raise


# --------------------------------------------------------------------------- run identity
def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _raw_paths(instance: Path) -> dict[str, list[Path]]:
    """The files a scenario names, by role, as the loader resolves them (relative to the scenario)."""
    from swarmsched.scenario.yamlio import read_yaml  # the scenario package brings pydantic

    raw, problems = read_yaml(instance)
    out: dict[str, list[Path]] = {"models": [], "files": []}
    if problems or not isinstance(raw, dict):
        return out
    entries = raw.get("spacecraft") if isinstance(raw.get("spacecraft"), list) else []
    models, data = set(), set()
    for e in entries:
        if not isinstance(e, dict):
            continue
        if isinstance(e.get("model"), str):
            models.add(e["model"])
        orbit = e.get("orbit")
        for key in ("tle_file", "omm_file"):
            if isinstance(orbit, dict) and isinstance(orbit.get(key), str):
                data.add(orbit[key])
    if isinstance(raw.get("ground_stations_file"), str):
        data.add(raw["ground_stations_file"])
    out["models"] = [instance.parent / p for p in sorted(models)]
    out["files"] = [instance.parent / p for p in sorted(data)]
    return out


def _model_files(instance: Path) -> list[Path]:
    """The model files a scenario names (as resolved by the loader: relative to the scenario)."""
    return _raw_paths(instance)["models"]


def input_files(instance_path: str | Path) -> list[Path]:
    """Every file a run of ``instance_path`` reads: the scenario, its models, TLE / OMM and stations files."""
    instance = Path(instance_path)
    paths = _raw_paths(instance)
    return [instance, *paths["models"], *paths["files"]]


def _hashes(paths) -> dict[str, str]:
    out = {}
    for p in paths:
        p = Path(p)
        try:
            out[str(p)] = _sha256(p) if p.is_file() else "missing"
        except OSError:
            out[str(p)] = "unreadable"
    return out


def run_identity(instance_path: str | Path, options: Mapping[str, Any], *,
                 horizon_s: float | None = None, step_s: float | None = None,
                 extra_files: Mapping[str, str | Path] | None = None) -> dict:
    """What makes a run this run: package version, file hashes, options, horizon and step.

    Parameters
    ----------
    instance_path : str or Path
        The scenario file; it, every model file and every data file it names (``tle_file``,
        ``omm_file``, ``ground_stations_file``) are hashed (SHA-256 of the bytes).
    options : mapping
        Every option of the command that changes results (method, fidelity, seeds...).
    horizon_s, step_s : float, optional
        Horizon and step of the run [s]; default: the scenario's ``duration_s`` / ``step_s``.
    extra_files : mapping, optional
        Other files the run reads, by the option that names them (``{"--state": path}``:
        a start state, a previous plan); hashed like the rest, a change is named by option.

    Returns
    -------
    dict
        ``{"version", "instance": {path: sha256}, "models": {path: sha256}, "files": {path:
        sha256}, "extra_files": {option: {path: sha256}}, "options", "horizon_s", "step_s"}``
        (plain JSON values).
    """
    from swarmsched.scenario.yamlio import (
        read_yaml,  # the scenario package brings pydantic
    )

    instance = Path(instance_path)
    raw, _ = read_yaml(instance)
    raw = raw if isinstance(raw, dict) else {}
    horizon = horizon_s if horizon_s is not None else raw.get("duration_s")
    step = step_s if step_s is not None else raw.get("step_s")
    paths = _raw_paths(instance)
    return {
        "version": __version__,
        "instance": {str(instance): _sha256(instance)},
        "models": {str(p): _sha256(p) for p in paths["models"] if p.is_file()},
        "files": _hashes(paths["files"]),
        "extra_files": {k: _hashes([v]) for k, v in sorted((extra_files or {}).items())},
        "options": {k: options[k] for k in sorted(options)},
        "horizon_s": float(horizon) if isinstance(horizon, (int, float)) else None,
        "step_s": float(step) if isinstance(step, (int, float)) else None,
    }


def _changed(old: Mapping[str, str], new: Mapping[str, str]) -> list[str]:
    """Names of the files of ``new`` whose bytes are not among ``old``'s (paths may have moved)."""
    if sorted(old.values()) == sorted(new.values()):
        return []
    seen = set(old.values())
    names = [Path(p).name for p, h in new.items() if h not in seen]
    gone = [Path(p).name for p, h in old.items() if h not in set(new.values())]
    return names or gone or ["a file"]


def identity_difference(old: Mapping[str, Any], new: Mapping[str, Any]) -> str:
    """What differs between two :func:`run_identity` records, in a few words ('' when equal).

    File paths may differ (a moved folder); the hashes must not.  A changed file is named.
    """
    diffs = []
    if old.get("version") != new.get("version"):
        diffs.append(f"version {old.get('version')} -> {new.get('version')}")
    for key, what in (("instance", "instance file"), ("models", "model file"), ("files", "data file")):
        changed = _changed(old.get(key) or {}, new.get(key) or {})
        if changed:
            diffs.append(f"{what} {', '.join(changed)} changed")
    x_old, x_new = old.get("extra_files") or {}, new.get("extra_files") or {}
    for k in sorted(set(x_old) | set(x_new)):
        changed = _changed(x_old.get(k) or {}, x_new.get(k) or {})
        if changed:
            diffs.append(f"{k} file {', '.join(changed)} changed")
    o_old, o_new = old.get("options") or {}, new.get("options") or {}
    for k in sorted(set(o_old) | set(o_new)):
        if o_old.get(k) != o_new.get(k):
            diffs.append(f"{k} {o_old.get(k)!r} -> {o_new.get(k)!r}")
    for k in ("horizon_s", "step_s"):
        if old.get(k) != new.get(k):
            diffs.append(f"{k} {old.get(k)} -> {new.get(k)}")
    return ", ".join(diffs)


def resume_or_refuse(out: Path, record: Path, outputs: list[Path], identity: Mapping[str, Any],
                     restart: bool = False) -> None:
    """Allow a run to resume from ``outputs`` only when ``record`` holds the same identity.

    Parameters
    ----------
    out : Path
        The output named in messages.
    record : Path
        The JSON record of the identity of the run that wrote ``outputs``.
    outputs : list of Path
        The files a resumed run would read (output table, journal).
    identity : mapping
        :func:`run_identity` of this run; written to ``record`` when the run may go on.
    restart : bool
        Remove ``outputs`` and ``record`` instead of comparing.

    Raises
    ------
    InputError
        One line: what differs, and ``--restart`` / another ``--out`` to start afresh.
    """
    import json

    existing = [p for p in dict.fromkeys(outputs) if p.exists()]
    if restart:
        for path in existing + [record]:
            path.unlink(missing_ok=True)
    elif existing:
        how = "use --restart to start afresh, or another --out"
        try:
            old = json.loads(record.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(Problem(str(out), "", NO_VALUE,
                                     f"holds results with no record of the run that wrote them ({record.name}); {how}")) from None
        except (OSError, ValueError) as error:
            raise InputError(Problem(str(out), "", NO_VALUE, f"its run record {record.name} is unreadable ({error}); {how}")) from None
        difference = identity_difference(old, identity)
        if difference:
            raise InputError(Problem(str(out), "", NO_VALUE, f"written by another run ({difference}); {how}"))
    write_atomic(record, json.dumps(dict(identity), indent=2, sort_keys=True) + "\n")
