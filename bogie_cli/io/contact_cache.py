"""Content-keyed on-disk cache of rigid contact tables built from profile files.

Every ``bogie simulate`` of a real-profile vehicle (model A's equivalent cone taken from the
profiles, models B/C's elastic contact) needs the rigid contact table of its profile pair; the
profile splines and the table search take about a second, more than the rest of a short run.
The table depends only on the profile files' bytes, the names they are read under and the
settings passed to :func:`bogie_cli.contact.geometry.contact_table`, so it is stored once and
read back by later processes.

Key and validity
----------------
The key is the SHA-256 of: the cache format, the bogie version, the versions of numpy, scipy
and numba (the spline fit and the compiled search), the source text of every module that
computes the table (``contact.geometry``, ``contact.profiles``, ``contact.table``,
``contact.hertz``, ``io.profile_files``, ``units``), each profile's bytes, kind and file name
(the name enters the table's description), and every setting of the call (gauge,
back-to-back, tape-circle radius, inclination, lateral range, points; floats by their exact
hexadecimal form). Editing any of these gives a new key, so an entry is never stale.

An entry is one ``.npz`` file, read with ``allow_pickle=False`` and checked before use: the
stored key must equal the file's key, the field names must be exactly those of
:class:`~bogie_cli.contact.table.ContactTable`, and every array must have its dtype and shape.
Anything else (a truncated write of another tool, a foreign file, a format of an older bogie)
is ignored and rebuilt. Entries are written to a temporary file in the cache folder and
renamed into place, so a reader never sees half an entry and two processes building the same
table at once both leave a complete one.

Location: ``$BOGIE_CACHE_DIR`` if set (``off`` disables the cache), else
``$XDG_CACHE_HOME/bogie`` or ``~/.cache/bogie``; the tables are in its ``contact/`` folder and
can be deleted at any time. An unwritable folder only costs the rebuild.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "CACHE_ENVIRONMENT_VARIABLE",
    "cache_directory",
    "cached_contact_table",
    "profile_contact_table",
    "table_key",
]

#: Environment variable naming the cache folder (``off`` switches the cache off).
CACHE_ENVIRONMENT_VARIABLE = "BOGIE_CACHE_DIR"
#: Version of the entry layout; part of the key.
CACHE_FORMAT = 2

_PACKAGE = Path(__file__).resolve().parents[1]
#: Modules whose source determines the table (relative to the package).
_SOURCES = ("contact/geometry.py", "contact/profiles.py", "contact/table.py", "contact/hertz.py",
            "io/profile_files.py", "units.py")
#: ContactTable arrays: name -> (dtype kind, number of columns; 0 for a vector).
_ARRAYS = {
    "lateral_displacement": ("f", 0),
    "rolling_radius": ("f", 2),
    "contact_angle": ("f", 2),
    "wheel_contact_lateral": ("f", 2),
    "rail_contact_lateral": ("f", 2),
    "wheelset_roll": ("f", 0),
    "wheelset_vertical": ("f", 0),
    "curvature_longitudinal": ("f", 2),
    "curvature_lateral": ("f", 2),
    "two_point_contact": ("b", 2),
    "second_branch": ("b", 2),
    "second_gap": ("f", 2),
    "second_ridge": ("f", 2),
    "second_rolling_radius": ("f", 2),
    "second_contact_angle": ("f", 2),
    "second_wheel_contact_lateral": ("f", 2),
    "second_rail_contact_lateral": ("f", 2),
    "second_curvature_longitudinal": ("f", 2),
    "second_curvature_lateral": ("f", 2),
}
_SCALARS = ("nominal_rolling_radius", "description", "key")

_code_digest: str | None = None


def cache_directory() -> Path | None:
    """Folder of the contact-table entries, or None when the cache is switched off."""
    configured = os.environ.get(CACHE_ENVIRONMENT_VARIABLE)
    if configured is not None and configured.strip():
        if configured.strip().lower() == "off":
            return None
        base = Path(configured).expanduser()
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        base = (Path(xdg) if xdg else Path.home() / ".cache") / "bogie"
    return base / "contact"


def _versions() -> dict[str, str]:
    import importlib

    from bogie_cli import __version__

    # The packages' own version attributes: the same text as their installed metadata, without
    # importlib.metadata's scan of every installed distribution (~5 ms per package per run).
    versions = {"bogie": __version__, "numpy": np.__version__}
    for package in ("scipy", "numba"):
        try:
            versions[package] = str(importlib.import_module(package).__version__)
        except ImportError:
            versions[package] = "absent"
    return versions


def _code() -> str:
    global _code_digest
    if _code_digest is None:
        digest = hashlib.sha256()
        for relative in _SOURCES:
            digest.update(relative.encode())
            try:
                digest.update((_PACKAGE / relative).read_bytes())
            except OSError:
                digest.update(b"missing")
        _code_digest = digest.hexdigest()
    return _code_digest


def _setting(value: Any) -> Any:
    # Exact: two settings that print alike but differ in the last bit give different tables.
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, float):
        return float(value).hex()
    if isinstance(value, np.floating):
        return float(value).hex()
    if isinstance(value, np.integer):
        return int(value)
    raise TypeError(f"contact cache setting of type {type(value).__name__}")


def table_key(profiles: Mapping[str, tuple[str | Path, str] | None],
              settings: Mapping[str, Any]) -> str:
    """Key of the table of ``profiles`` (slot -> (file, kind) or None) built with ``settings``.

    Parameters
    ----------
    profiles : mapping
        ``{"wheel": (path, "wheel"), "rail": (path, "rail"), "wheel_right": None, ...}``.
    settings : mapping
        Keyword arguments of :func:`bogie_cli.contact.geometry.contact_table` [SI].

    Returns
    -------
    str
        64 hexadecimal digits.

    Raises
    ------
    OSError
        If a profile file cannot be read.
    """
    files = {}
    for slot, entry in sorted(profiles.items()):
        if entry is None:
            files[slot] = None
            continue
        path, kind = Path(entry[0]), entry[1]
        files[slot] = {"name": path.name, "kind": kind,
                       "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    document = {
        "format": CACHE_FORMAT,
        "versions": _versions(),
        "code": _code(),
        "profiles": files,
        "settings": {name: _setting(value) for name, value in sorted(settings.items())},
    }
    text = json.dumps(document, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _layout_matches() -> bool:
    # A ContactTable that gained or lost a field is built, never half-restored from an entry.
    from dataclasses import fields

    from bogie_cli.contact.table import ContactTable

    names = {f.name for f in fields(ContactTable)}
    return names == set(_ARRAYS) | {"nominal_rolling_radius", "description"}


def _entry_path(directory: Path, key: str) -> Path:
    return directory / f"table-{key}.npz"


def _load(path: Path, key: str):
    """The table stored at ``path`` if it is a complete, well-formed entry of ``key``."""
    from bogie_cli.contact.table import ContactTable

    try:
        with np.load(path, allow_pickle=False) as stored:
            if set(stored.files) != set(_ARRAYS) | set(_SCALARS):
                return None
            data = {name: stored[name] for name in stored.files}
    except FileNotFoundError:
        return None
    except Exception:  # noqa: BLE001 - any unreadable entry is rebuilt, never trusted
        return None
    if data["key"].shape != () or str(data["key"]) != key:
        return None
    grid = data["lateral_displacement"]
    if grid.ndim != 1 or grid.size < 2:
        return None
    n = grid.size
    for name, (kind, columns) in _ARRAYS.items():
        array = data[name]
        shape = (n,) if columns == 0 else (n, columns)
        if array.shape != shape or array.dtype.kind != kind or \
                (kind == "f" and array.dtype != np.float64):
            return None
    nominal, description = data["nominal_rolling_radius"], data["description"]
    if nominal.shape != () or nominal.dtype != np.float64 or \
            description.shape != () or description.dtype.kind != "U":
        return None
    return ContactTable(**{name: data[name] for name in _ARRAYS},
                        nominal_rolling_radius=float(nominal), description=str(description))


def _store(path: Path, key: str, table: Any) -> None:
    """Write the entry atomically; a folder that cannot be written is left alone."""
    arrays = {name: np.asarray(getattr(table, name)) for name in _ARRAYS}
    arrays["nominal_rolling_radius"] = np.array(float(table.nominal_rolling_radius))
    arrays["description"] = np.array(str(table.description))
    arrays["key"] = np.array(key)
    temporary = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(prefix=path.stem + ".", suffix=".tmp",
                                             dir=path.parent)
        with os.fdopen(handle, "wb") as stream:
            np.savez(stream, **arrays)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, 0o644)  # mkstemp's 0600 would hide a shared cache from others
        os.replace(temporary, path)
        temporary = None
    except OSError:
        pass
    finally:
        if temporary is not None:
            try:
                os.unlink(temporary)
            except OSError:
                pass


def cached_contact_table(key: str | None, build: Callable[[], Any]):
    """The table of ``key`` from the cache, else ``build()`` stored under ``key``.

    Parameters
    ----------
    key : str or None
        From :func:`table_key`; None builds without the cache.
    build : callable
        Returns the :class:`~bogie_cli.contact.table.ContactTable` when there is no valid entry.
    """
    directory = cache_directory()
    if key is None or directory is None or not _layout_matches():
        return build()
    path = _entry_path(directory, key)
    table = _load(path, key)
    if table is not None:
        return table
    table = build()
    _store(path, key, table)
    return table


def profile_contact_table(wheel: str | Path, rail: str | Path, *,
                          wheel_right: str | Path | None = None,
                          rail_right: str | Path | None = None, **settings: Any):
    """Rigid contact table of profile files, through the cache.

    Reads the profiles and runs :func:`bogie_cli.contact.geometry.contact_table` only when the
    cache has no valid entry, so a cached run imports neither the spline fit nor the search.

    Parameters
    ----------
    wheel, rail : str or Path
        Left (or both) wheel and rail profile files.
    wheel_right, rail_right : str or Path, optional
        Right-side profile files.
    **settings
        Keyword arguments of ``contact_table`` (``gauge`` [m], ``back_to_back`` [m],
        ``wheel_radius`` [m], ``inclination`` [rad], ``y_max`` [m], ``points`` [1]).

    Returns
    -------
    ContactTable
    """
    profiles = {"wheel": (wheel, "wheel"), "rail": (rail, "rail"),
                "wheel_right": None if wheel_right is None else (wheel_right, "wheel"),
                "rail_right": None if rail_right is None else (rail_right, "rail")}

    def build():
        from bogie_cli.contact.geometry import contact_table
        from bogie_cli.io.profile_files import read_profile

        left = [read_profile(*profiles[slot]) for slot in ("wheel", "rail")]
        options = dict(settings)
        for slot in ("wheel_right", "rail_right"):
            if profiles[slot] is not None:
                options[slot] = read_profile(*profiles[slot])
        return contact_table(*left, **options)

    key = None
    if cache_directory() is not None:
        try:
            key = table_key(profiles, settings)
        except OSError:
            key = None  # unreadable file: the build reports it with the reader's message
    return cached_contact_table(key, build)
