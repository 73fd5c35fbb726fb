"""Self-describing HDF5 result files, written atomically (ARCHITECTURE section 4).

Layout of a simulation file::

    attrs: filetype="bogie.simulation", format_version, software_version, created_utc, status
    scenario            validated scenario as YAML text (attrs: sha256)
    time                (n,) [s]
    states/<body>/<dof> datasets with attrs units, description
    contact/<wheelset>/<side>/<quantity>
    metrics/<group>/<name>   scalars with attrs units, method, optional limit
    metrics (attrs)          skipped_names, skipped_reasons: metrics not computed and why

Files are written to a temporary file in the destination folder and renamed on success, so a
crash never leaves a partial file under the final name. While a file is written its advisory
lock ``<file>.lock`` holds the writer's pid and host (:func:`write_lock`): a second writer of the
same file is refused, a lock whose process is gone is taken over. Readers check ``filetype`` and
``format_version``.

Faults (issue 14 item 5): SIGTERM or Ctrl-C while the lock is held removes the temporary file
and the lock and leaves the old file as it was (:mod:`bogie_cli.interrupts`); the temporaries
of a SIGKILLed writer (``.<name>.<pid>.XXXXXXXX.tmp``) are removed by the next write of the same
target; a full device, an exceeded quota or file-size limit or a read-only file system is one
:class:`bogie_cli.errors.OutputError` (exit code 2) naming the file, with the old file intact.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import gc
import hashlib
import os
import platform
import re
import shutil
import sys
import tempfile
import time
import traceback
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from bogie_cli import __version__
from bogie_cli.errors import ResultFileError

FORMAT_VERSION = 1
SIMULATION_FILETYPE = "bogie.simulation"


def check_output_path(path: str | Path) -> Path:
    """Check that a result file can be written at ``path`` (before a long computation).

    Raises
    ------
    InputError
        If ``path`` is a folder, or its folder cannot be created or written.
    """
    from bogie_cli.errors import InputError

    path = Path(path)
    if path.is_dir():
        raise InputError("the output path is a folder; give a file name such as run.h5.",
                         file=str(path), field="output")
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"cannot create the output folder ({error.strerror}).", file=str(path),
                         field="output") from None
    if not os.access(folder, os.W_OK):
        raise InputError("the output folder is not writable.", file=str(path), field="output")
    return path


#: Compression of large datasets when a writer does not choose: none. Measured on the default
#: scenario (bench/startup.py --compression): gzip level 4 + shuffle costs about 0.25 s of a
#: 1 s command for files about 20 % smaller, lzf about 0.05 s for about 10 %; uncompressed files
#: are also the ones every HDF5 reader opens without a filter plugin (lzf is h5py's own).
DEFAULT_COMPRESSION = "none"

#: Dataset creation options of each compression setting (``solver.compression``).
COMPRESSION_OPTIONS: dict[str, dict[str, Any]] = {
    "none": {},
    "lzf": {"compression": "lzf", "shuffle": True},
    "gzip": {"compression": "gzip", "compression_opts": 4, "shuffle": True},
}

# Compression chosen for each file being written by atomic_h5, by its (temporary) file name, so
# that the dataset writers below need no extra argument threaded through every caller.
_FILE_COMPRESSION: dict[str, str] = {}


#: Lock files this process holds: lock path -> (pid, depth). The pid tells a forked child that
#: a lock it inherited in this table is its parent's, not its own.
_HELD_LOCKS: dict[str, tuple[int, int]] = {}


def lock_path(path: str | Path) -> Path:
    """The advisory lock file of a result file: ``<path>.lock`` beside it."""
    path = Path(path)
    return path.with_name(path.name + ".lock")


def _lock_owner(lock: Path) -> tuple[int | None, str]:
    """(pid, host) written in a lock file; pid None when the file is empty or unreadable."""
    try:
        words = lock.read_text(encoding="ascii", errors="replace").split()
    except OSError:
        return None, ""
    try:
        return int(words[0]), (words[1] if len(words) > 1 else "")
    except (IndexError, ValueError):
        return None, ""


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by another user
        return True
    except OSError:
        return False
    return True


#: A lock file younger than this with no pid in it yet is being written by its creator [s].
_FRESH_LOCK_SECONDS = 10.0


def _is_stale(lock: Path) -> tuple[bool, int | None, str]:
    pid, host = _lock_owner(lock)
    if pid is None:
        try:
            age = time.time() - lock.stat().st_mtime
        except FileNotFoundError:
            return True, None, ""
        return age > _FRESH_LOCK_SECONDS, None, host
    if host and host != platform.node():
        return False, pid, host  # another machine's process cannot be checked from here
    return not _process_alive(pid), pid, host


def _create_lock(lock: Path) -> bool:
    try:
        handle = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
    except FileExistsError:
        return False
    except OSError as error:
        _refuse_write(error, lock, "the lock file cannot be created")
    try:
        with os.fdopen(handle, "w", encoding="ascii") as stream:
            stream.write(f"{os.getpid()} {platform.node()}\n")
    except OSError as error:
        with contextlib.suppress(OSError):
            lock.unlink()
        _refuse_write(error, lock, "the lock file cannot be written")
    return True


def _refuse_write(error: OSError, lock: Path, what: str) -> None:
    """Raise :class:`OutputError` for a device or space error, else ``error`` itself."""
    from bogie_cli.errors import OutputError

    why = _write_failure(error)
    if why is None:
        raise error
    target = lock.with_name(lock.name.removesuffix(".lock"))
    raise OutputError(f"{what} ({why}); nothing was written.", file=str(target)) from None


def _take_over_stale(lock: Path, stale_pid: int | None) -> None:
    """Move a stale lock aside, unless another process replaced it meanwhile."""
    aside = lock.with_name(f"{lock.name}.stale.{os.getpid()}")
    try:
        os.replace(lock, aside)
    except FileNotFoundError:
        return
    if _lock_owner(aside)[0] == stale_pid:
        aside.unlink(missing_ok=True)
        return
    # Another writer took the stale lock over between our look and the move: put its lock back
    # (link fails if yet another one exists, in which case that one holds the file).
    with contextlib.suppress(OSError):
        os.link(aside, lock)
    aside.unlink(missing_ok=True)


@contextlib.contextmanager
def write_lock(path: str | Path) -> Iterator[None]:
    """Hold the advisory lock of a result file while writing it.

    The lock is the file ``<path>.lock`` created with ``O_CREAT | O_EXCL`` and holding the pid and
    host of its writer; it is removed when the block ends. A lock whose process is gone (a
    SIGKILLed writer) is taken over. The lock is re-entrant within one process, so a command
    that holds it over a read-modify-write cycle (``gsa run``) can call :func:`atomic_h5` inside.

    Parameters
    ----------
    path : str or Path
        Result file to be written.

    Raises
    ------
    InputError
        If another live process holds the lock (the message names the file and the pid).
    """
    from bogie_cli.interrupts import cleanup_on_signals

    # SIGTERM while the lock is held unwinds through the finally below (and the temporary file
    # of atomic_h5) instead of killing the process with both left behind.
    with cleanup_on_signals():
        yield from _hold_lock(path)


def _hold_lock(path: str | Path) -> Iterator[None]:
    from bogie_cli.errors import InputError

    lock = lock_path(path)
    key = str(lock.resolve())
    held = _HELD_LOCKS.get(key)
    if held is not None and held[0] == os.getpid():
        _HELD_LOCKS[key] = (held[0], held[1] + 1)
        try:
            yield
        finally:
            pid, depth = _HELD_LOCKS[key]
            _HELD_LOCKS[key] = (pid, depth - 1)
        return
    for _ in range(5):  # a few rounds: another writer may race for a stale lock
        if _create_lock(lock):
            break
        stale, pid, host = _is_stale(lock)
        if not stale:
            holder = "a process that has not written its pid yet" if pid is None else (
                f"process {pid}" + (f" on host {host}" if host and host != platform.node()
                                    else ""))
            raise InputError(
                f"the file is being written by another bogie command ({holder}; lock file "
                f"'{lock}'). Wait for it to finish, or choose another output; if no such "
                "process runs any more, delete the lock file.", file=str(path), field="output")
        _take_over_stale(lock, pid)
    else:
        raise InputError(f"could not take the lock file '{lock}' over from a finished process; "
                         "delete it and retry.", file=str(path), field="output")
    _HELD_LOCKS[key] = (os.getpid(), 1)
    try:
        yield
    finally:
        _HELD_LOCKS.pop(key, None)
        # Only remove our own lock: a lock taken over by someone else is theirs.
        if _lock_owner(lock)[0] == os.getpid():
            with contextlib.suppress(OSError):
                lock.unlink()


@contextlib.contextmanager
def atomic_h5(path: str | Path, copy_existing: bool = False,
              compression: str | None = None) -> Iterator[h5py.File]:
    """Open an HDF5 file for writing that appears under ``path`` only if the block succeeds.

    Parameters
    ----------
    path : str or Path
        Final file name.
    copy_existing : bool
        Start from a copy of the existing file and amend it (for post-processors that add a
        group); the original is replaced only on success, so on failure it is as before.
    compression : {"none", "lzf", "gzip"} or None
        Filter of the large datasets written by :func:`write_dataset` into this file
        (``None``: :data:`DEFAULT_COMPRESSION`).

    Raises
    ------
    InputError
        If another live process is writing ``path`` (its :func:`write_lock` is held), so two
        concurrent commands with one output cannot both report success with one result lost.
    """
    compression = DEFAULT_COMPRESSION if compression is None else compression
    if compression not in COMPRESSION_OPTIONS:
        raise ValueError(f"unknown compression {compression!r}; expected one of "
                         f"{', '.join(COMPRESSION_OPTIONS)}")
    path = check_output_path(path)
    folder = path.parent if str(path.parent) else Path(".")
    with write_lock(path):
        yield from _write_atomically(path, folder, copy_existing, compression)


def temporary_pattern(path: str | Path) -> re.Pattern[str]:
    """Names of the temporary files :func:`atomic_h5` writes beside ``path``.

    ``.<name>.<pid>.<8 random characters>.tmp`` (the pid of the writer; files of releases before
    the pid was added lack it): the random part of :func:`tempfile.mkstemp` is exactly 8
    characters of ``[a-z0-9_]``, so another target's temporaries never match.
    """
    return re.compile(rf"^\.{re.escape(Path(path).name)}\.(?:\d+\.)?[a-z0-9_]{{8}}\.tmp$")


def remove_stale_temporaries(path: str | Path) -> list[Path]:
    """Delete the temporary files a killed writer of ``path`` left beside it.

    Called with the write lock of ``path`` held: every writer of ``path`` takes that lock, so
    no live process is writing any of these files (a SIGKILL leaves its temporary behind; the
    next write to the same target removes it).

    Returns
    -------
    list of Path
        The files removed.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    pattern = temporary_pattern(path)
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if pattern.match(entry.name) and entry.is_file(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.remove(entry.path)
                removed.append(Path(entry.path))
    return removed


#: errno values of a write that failed for lack of room or of a writable device.
_WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EIO, errno.EROFS}
#: The same conditions in the text of HDF5's errors (h5py's OSError carries no errno).
_WRITE_ERROR_TEXTS = {
    "No space left on device": "the device is full (no space left)",
    "Disk quota exceeded": "the disk quota is exceeded",
    "File too large": "the file size limit is reached (file too large)",
    "Input/output error": "the device reported an input/output error",
    "Read-only file system": "the file system is read-only",
}


class _EarlierWriteFailure(OSError):
    """A write of this file failed earlier and HDF5 could only report it as ignored."""

    def __init__(self, why: str):
        self.why = why
        super().__init__(errno.EIO, f"an earlier write failed: {why}")


def _write_failure(error: BaseException) -> str | None:
    """Why a write failed, when ``error`` (or one it chains) is a device or space error."""
    seen = 0
    while error is not None and seen < 10:
        if isinstance(error, _EarlierWriteFailure):
            return error.why
        if isinstance(error, (OSError, RuntimeError)):
            if isinstance(error, OSError) and error.errno in _WRITE_ERRNOS:
                return {errno.ENOSPC: _WRITE_ERROR_TEXTS["No space left on device"],
                        errno.EDQUOT: _WRITE_ERROR_TEXTS["Disk quota exceeded"],
                        errno.EFBIG: _WRITE_ERROR_TEXTS["File too large"],
                        errno.EIO: _WRITE_ERROR_TEXTS["Input/output error"],
                        errno.EROFS: _WRITE_ERROR_TEXTS["Read-only file system"]}[error.errno]
            text = str(error)
            for needle, why in _WRITE_ERROR_TEXTS.items():
                if needle in text or ("errno = 28" in text and needle.startswith("No space")):
                    return why
        error = error.__cause__ or error.__context__
        seen += 1
    return None


#: Temporary files being written -> the first write failure HDF5 reported only as an "ignored"
#: exception: when the device is full, HDF5 fails to flush an object's metadata as h5py frees
#: the object, and h5py can only print that (hundreds of traceback blocks) and go on.
_SWALLOWED_FAILURES: dict[str, str | None] = {}


def _swallowed(error: BaseException | None) -> bool:
    """Record a write failure HDF5 reports while h5py frees an object; True if it was one.

    Only the reason is kept: the exception's traceback holds the object being freed, and
    keeping it alive crashes the interpreter.
    """
    why = None if error is None else _write_failure(error)
    if not _SWALLOWED_FAILURES or why is None:
        return False
    for name, first in _SWALLOWED_FAILURES.items():
        if first is None:
            _SWALLOWED_FAILURES[name] = why
    return True


def _record_unraisable(arguments: Any) -> None:
    if not _swallowed(arguments.exc_value):
        _previous_hooks["unraisable"](arguments)


def _record_printed(kind: type, error: BaseException, trace: Any) -> None:
    # h5py's __dealloc__ prints the full traceback (sys.excepthook) before the "ignored" line.
    if not _swallowed(error):
        _previous_hooks["except"](kind, error, trace)


_previous_hooks: dict[str, Any] = {}


@contextlib.contextmanager
def _catching_swallowed_failures(temporary: str) -> Iterator[None]:
    if sys.unraisablehook is not _record_unraisable:
        _previous_hooks["unraisable"] = sys.unraisablehook
        _previous_hooks["except"] = sys.excepthook
        sys.unraisablehook = _record_unraisable
        sys.excepthook = _record_printed
    _SWALLOWED_FAILURES[temporary] = None
    try:
        yield
    finally:
        _SWALLOWED_FAILURES.pop(temporary, None)
        if not _SWALLOWED_FAILURES and sys.unraisablehook is _record_unraisable:
            sys.unraisablehook = _previous_hooks.pop("unraisable")
            sys.excepthook = _previous_hooks.pop("except")


def _write_atomically(path: Path, folder: Path, copy_existing: bool,
                      compression: str) -> Iterator[h5py.File]:
    from bogie_cli.errors import OutputError

    remove_stale_temporaries(path)
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.",
                                             suffix=".tmp", dir=folder)
    except OSError as error:
        why = _write_failure(error)
        if why is None:
            raise
        raise OutputError(f"{why}; nothing was written.", file=str(path)) from None
    os.close(handle)
    why = None
    with _catching_swallowed_failures(temporary):
        try:
            if copy_existing:
                shutil.copyfile(path, temporary)
            with h5py.File(temporary, "a" if copy_existing else "w") as h5:
                _FILE_COMPRESSION[h5.filename] = compression
                try:
                    yield h5
                finally:
                    _FILE_COMPRESSION.pop(h5.filename, None)
            # A failure HDF5 could only report as ignored means the file is incomplete: never
            # rename it over the target.
            failure = _SWALLOWED_FAILURES.get(temporary)
            if failure is not None:
                raise _EarlierWriteFailure(failure)
            # mkstemp creates 0600; give the file the mode a plain open() would (umask
            # applies), so part files on a shared cluster file system stay readable by the group.
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(temporary, 0o666 & ~umask)
            os.replace(temporary, path)
            return
        except BaseException as error:
            with contextlib.suppress(OSError):
                os.remove(temporary)
            why = None if isinstance(error, (KeyboardInterrupt, SystemExit)) else \
                _write_failure(error)
            if why is None:
                raise
            # The writer's frames hold h5py objects of the failed file: free them now, while
            # their flush errors are still collected here instead of printed later.
            traceback.clear_frames(error.__traceback__)
            del error
            gc.collect()
    old = ("the file under this name is as it was before"
           if path.exists() else "no file was left under this name")
    raise OutputError(f"{why} while writing it; the partial copy was removed and {old}. Free "
                      "some space (or choose another output folder) and run again.",
                      file=str(path))


def provenance() -> dict[str, str]:
    """Software and platform provenance written into every file."""
    import numba
    import scipy

    return {
        "software": "bogie",
        "software_version": __version__,
        "python_version": sys.version.split()[0],
        "numpy_version": np.__version__,
        "scipy_version": scipy.__version__,
        "numba_version": numba.__version__,
        "h5py_version": h5py.__version__,
        "platform": platform.platform(),
    }


def utc_now() -> str:
    """Current UTC time as ISO 8601 text (the only non-reproducible content of a file)."""
    return _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()


def write_header(h5: h5py.File, filetype: str, status: str) -> None:
    """Write the root attributes every bogie file carries."""
    h5.attrs["filetype"] = filetype
    h5.attrs["format_version"] = FORMAT_VERSION
    h5.attrs["software_version"] = __version__
    h5.attrs["created_utc"] = utc_now()
    h5.attrs["status"] = status
    group = h5.require_group("provenance")
    for key, value in provenance().items():
        group.attrs[key] = value


def write_text(h5: h5py.File | h5py.Group, name: str, text: str) -> None:
    """Store a text document (e.g. the validated scenario YAML) with its SHA-256."""
    dataset = h5.create_dataset(name, data=text, dtype=h5py.string_dtype("utf-8"))
    dataset.attrs["sha256"] = hashlib.sha256(text.encode("utf-8")).hexdigest()


#: Variable-length UTF-8 text, as h5py stores a ``str`` attribute (file and memory types).
_TEXT_DTYPE = h5py.string_dtype("utf-8")
_TEXT_FILE_TYPE = h5py.h5t.py_create(_TEXT_DTYPE, logical=True)
_TEXT_MEMORY_TYPE = h5py.h5t.py_create(_TEXT_DTYPE)
#: A scalar dataspace, shared: HDF5 copies a dataspace into every object created with it.
_SCALAR_SPACE = h5py.h5s.create_simple(())
#: Creation properties of an uncompressed dataset as ``Group.create_dataset`` sets them (no
#: time stamps, attribute creation order not tracked); HDF5 copies them into each dataset.
_PLAIN_DATASET = h5py.h5p.create(h5py.h5p.DATASET_CREATE)
_PLAIN_DATASET.set_obj_track_times(False)
_PLAIN_DATASET.set_attr_creation_order(0)
#: File types by numpy dtype and dataspaces by shape, made once per process.
_FILE_TYPES: dict[np.dtype, Any] = {}
_SPACES: dict[tuple[int, ...], Any] = {}


def write_text_attributes(node: h5py.Dataset | h5py.Group, texts: Mapping[str, str],
                          replace: bool = True) -> None:
    """Write ``str`` attributes of a node (an attribute of the same name is replaced; with
    ``replace=False`` the caller knows there is none, e.g. on a node it has just created).

    The same scalar variable-length UTF-8 attributes as ``node.attrs[name] = text``, written
    with h5py's low-level calls: its high-level path (type guessing, an existence check, two
    type objects per attribute) was a third of writing a result file (857 attributes of the
    default run, bench/startup.py).
    """
    space = _SCALAR_SPACE
    for name, text in texts.items():
        encoded = name.encode("utf-8")
        if replace and h5py.h5a.exists(node.id, encoded):  # as attrs[name] = text does
            h5py.h5a.delete(node.id, encoded)
        attribute = h5py.h5a.create(node.id, encoded, _TEXT_FILE_TYPE, space)
        try:
            attribute.write(np.array(text, dtype=_TEXT_DTYPE), mtype=_TEXT_MEMORY_TYPE)
        finally:
            attribute.close()


def _file_compression(group: h5py.Group) -> str:
    # The file's name from the object's identifier: ``group.file`` builds a File object on
    # every call (a tenth of the write time of a result file).
    name = h5py.h5f.get_name(group.id).decode("utf-8", "surrogateescape")
    return _FILE_COMPRESSION.get(name, DEFAULT_COMPRESSION)


def write_dataset(
    group: h5py.Group,
    name: str,
    data: Any,
    units: str,
    description: str,
    compress: bool = True,
) -> h5py.Dataset:
    """Create a dataset with ``units`` and ``description`` attributes.

    With ``compress``, arrays of at least 1024 values use the compression of the file chosen in
    :func:`atomic_h5` (``solver.compression`` for simulation files; default
    :data:`DEFAULT_COMPRESSION`); the filters are deterministic, so the same data give the same
    bytes (reproducible files apart from timestamps). Uncompressed numeric arrays are created
    with h5py's low-level calls, with the creation properties ``group.create_dataset`` gives
    them (no time stamps, contiguous layout): the high-level path cost as much again as the
    data written.
    """
    array = np.asarray(data)
    kwargs: dict[str, Any] = {}
    if compress and array.ndim >= 1 and array.size >= 1024:
        kwargs = dict(COMPRESSION_OPTIONS[_file_compression(group)])
    if (kwargs or array.dtype.kind not in "biuf" or array.ndim == 0 or "/" in name
            or h5py.get_config().track_order):
        dataset = group.create_dataset(name, data=array, **kwargs)
    else:
        # What h5py's make_new_dset does for these arguments, without its option handling.
        array = np.ascontiguousarray(array)
        file_type = _FILE_TYPES.get(array.dtype)
        if file_type is None:
            file_type = _FILE_TYPES[array.dtype] = h5py.h5t.py_create(array.dtype, logical=1)
        space = _SPACES.get(array.shape)
        if space is None:
            if len(_SPACES) > 64:  # runs of many lengths in one process: keep a few
                _SPACES.clear()
            space = _SPACES[array.shape] = h5py.h5s.create_simple(array.shape)
        identifier = h5py.h5d.create(group.id, group._e(name), file_type, space,
                                     dcpl=_PLAIN_DATASET)
        identifier.write(h5py.h5s.ALL, h5py.h5s.ALL, array)
        dataset = h5py.Dataset(identifier)
    if isinstance(units, str) and isinstance(description, str):
        write_text_attributes(dataset, {"units": units, "description": description},
                              replace=False)
    else:
        dataset.attrs["units"] = units
        dataset.attrs["description"] = description
    return dataset


def write_metric(
    h5: h5py.File,
    name: str,
    value: float,
    units: str,
    method: str,
    limit: float | None = None,
    extra: Mapping[str, Any] | None = None,
) -> None:
    """Write a scalar metric at ``metrics/<group>/<name>`` (``name`` is ``"group.name"``)."""
    group_name, _, leaf = name.partition(".")
    group = h5.require_group(f"metrics/{group_name}")
    if leaf in group:
        del group[leaf]
    dataset = group.create_dataset(leaf, data=float(value))
    write_text_attributes(dataset, {"units": str(units), "method": str(method)})
    if limit is not None:
        dataset.attrs["limit"] = float(limit)
    for key, item in (extra or {}).items():
        dataset.attrs[key] = item


def write_skipped_metrics(h5: h5py.File, skipped: Mapping[str, str]) -> None:
    """Record the metrics that were not computed, with their reasons.

    A name is a metric (``"safety.stability_rms"``), a whole group (``"comfort"``) or
    ``"all"``. They are stored as the string-array attributes ``skipped_names`` and
    ``skipped_reasons`` of the ``metrics`` group (same order), and as one line of text in the
    root attribute ``skipped_metrics``; earlier entries are replaced.
    """
    group = h5.require_group("metrics")
    for key in ("skipped_names", "skipped_reasons"):
        if key in group.attrs:
            del group.attrs[key]
    if "skipped_metrics" in h5.attrs:
        del h5.attrs["skipped_metrics"]
    if not skipped:
        return
    names = [str(name) for name in skipped]
    text = h5py.string_dtype("utf-8")
    group.attrs.create("skipped_names", np.array(names, dtype=object), dtype=text)
    group.attrs.create("skipped_reasons", np.array([str(skipped[n]) for n in names],
                                                   dtype=object), dtype=text)
    h5.attrs["skipped_metrics"] = "; ".join(f"{name}: {skipped[name]}" for name in names)


def open_result(path: str | Path, filetype: str | None = None) -> h5py.File:
    """Open a bogie HDF5 file for reading after checking its type and format version.

    The file is a :class:`CheckedFile`: inside ``with open_result(...) as h5:`` an h5py, numpy
    or YAML error (a damaged chunk, a missing dataset, datasets of inconsistent lengths, a
    string where numbers belong) becomes one :class:`ResultFileError` naming the file and the
    dataset, so every reader reports a damaged or foreign file the same way (exit code 2).

    Raises
    ------
    ResultFileError
        If the file is missing, not HDF5, not a bogie file, of another type, or newer.
    """
    path = Path(path)
    if not path.exists():
        raise ResultFileError("the file does not exist.", file=str(path))
    try:
        h5 = CheckedFile(path, "r")
    except OSError as error:
        raise ResultFileError(f"not a readable HDF5 file ({error}).", file=str(path)) from None
    found = h5.attrs.get("filetype")
    if found is None:
        h5.close()
        raise ResultFileError("not a bogie file (no 'filetype' attribute).", file=str(path))
    if filetype is not None and str(found) != filetype:
        h5.close()
        raise ResultFileError(f"expected a '{filetype}' file, found '{found}'.", file=str(path))
    raw_version = h5.attrs.get("format_version", 0)
    try:
        version = int(np.asarray(raw_version).item())
        if version != np.asarray(raw_version).item():
            raise ValueError
    except (TypeError, ValueError, OverflowError):
        h5.close()
        raise ResultFileError(
            f"'format_version' is {_excerpt(raw_version)}, not a whole number; the file was not "
            "written by bogie or is damaged.", file=str(path), field="format_version") from None
    if version > FORMAT_VERSION:
        h5.close()
        raise ResultFileError(
            f"format version {version} is newer than this bogie supports ({FORMAT_VERSION}).",
            file=str(path),
        )
    if str(found) == SIMULATION_FILETYPE:
        try:
            _check_time_histories(h5, path)
        except BaseException:
            h5.close()
            raise
    return h5


#: Groups of a simulation file whose datasets are sampled like ``time`` (first axis).
_TIME_HISTORY_GROUPS = ("distance", "states", "contact", "track", "accelerations")


def _check_time_histories(h5: h5py.File, path: str | Path) -> None:
    """Every time history of a simulation file is numeric and as long as ``time``.

    Only shapes and types are read (no data), so this costs milliseconds; a file whose
    datasets were truncated or replaced is refused here instead of failing inside numpy.
    """
    if "time" not in h5:
        return  # readers that need it say so
    problems: list[str] = []

    def check(name: str, dataset_id: Any) -> None:
        # Dimension scales (io.axes: time linked into groups, labels of extra axes) are
        # coordinates, not signals; time itself is checked below.
        if problems or h5py.h5ds.is_scale(dataset_id):
            return
        kind = dataset_id.dtype.kind
        shape = dataset_id.shape
        if kind not in "biuf":
            problems.append(f"'{name}' holds {dataset_id.dtype} values, not numbers")
        elif len(shape) == 0 or shape[0] != n:
            length = "a scalar" if len(shape) == 0 else f"{shape[0]} samples"
            problems.append(f"'{name}' has {length}, 'time' has {n}")

    time = h5["time"]
    if not isinstance(time, h5py.Dataset) or time.ndim != 1 or time.dtype.kind not in "biuf":
        raise ResultFileError("'time' is not a one-dimensional numeric dataset.",
                              file=str(path), field="time")
    n = time.shape[0]
    for group in _TIME_HISTORY_GROUPS:
        node = h5.get(group)
        if isinstance(node, h5py.Dataset):
            check(group, node.id)
        elif isinstance(node, h5py.Group):
            # h5py's low-level walk: building a high-level object per dataset cost ~0.2 s per
            # open on a file of a few hundred signals (bogie inspect, every reader)
            found: list[bytes] = []

            def visit(name: bytes, info: Any, found: list[bytes] = found) -> None:
                if info.type == h5py.h5o.TYPE_DATASET:
                    found.append(name)

            h5py.h5o.visit(node.id, visit, info=True)
            for raw in found:
                name = f"{group}/{raw.decode('utf-8')}"
                check(name, h5py.h5d.open(h5.id, name.encode("utf-8")))
                if problems:
                    break
        if problems:
            field = problems[0].split("'")[1]
            raise ResultFileError(f"inconsistent time histories: {problems[0]} (the file is "
                                  "damaged or was not written by bogie simulate).",
                                  file=str(path), field=field)


def read_metrics(h5: h5py.File) -> dict[str, dict[str, Any]]:
    """Read every ``metrics/<group>/<name>`` scalar into ``{"group.name": {value, units, ...}}``."""
    metrics: dict[str, dict[str, Any]] = {}
    if "metrics" not in h5:
        return metrics

    def visit(name: str, node: Any) -> None:
        if isinstance(node, h5py.Dataset) and node.shape == ():
            entry = {"value": float(node[()])}
            for key, value in node.attrs.items():
                entry[key] = value.item() if isinstance(value, np.generic) else value
            metrics[name.replace("/", ".")] = entry

    h5["metrics"].visititems(visit)
    return metrics


#: Errors of h5py, numpy and the YAML parser that, raised while reading a file, mean the file is
#: damaged or not laid out as bogie writes it (not a defect of the reader).
_READ_ERRORS = (OSError, KeyError, ValueError, TypeError, IndexError, AttributeError,
                RuntimeError, UnicodeDecodeError)


def _excerpt(value: Any, limit: int = 40) -> str:
    from bogie_cli.errors import excerpt

    return excerpt(value, limit)


class CheckedFile(h5py.File):
    """An h5py file (read side) whose ``with`` block turns read errors into
    :class:`ResultFileError` naming the file and the dataset being read.

    The dataset is the innermost h5py object on the failing call's stack (the dataset whose
    chunk failed to decode, the group that lacks a member), else the last path read from the
    file; the message quotes the library's error text only as a short excerpt.
    """

    _last_read: str | None = None

    def __getitem__(self, name: Any) -> Any:
        if isinstance(name, (str, bytes)):
            text = name.decode("utf-8", "replace") if isinstance(name, bytes) else name
            self._last_read = text.lstrip("/")
        return super().__getitem__(name)

    def __exit__(self, exc_type: Any, exc: Any, traceback: Any) -> None:
        from bogie_cli.errors import BogieError

        filename = self.filename
        where = _failing_node(traceback) or self._last_read
        super().__exit__(exc_type, exc, traceback)
        if exc is None or isinstance(exc, BogieError):
            return
        # A YAML error can only come from a yaml already imported (importing it here cost
        # `bogie inspect` a sixth of its time on every file).
        yaml = sys.modules.get("yaml")
        yaml_errors = (yaml.YAMLError,) if yaml is not None else ()
        if isinstance(exc, (*_READ_ERRORS, *yaml_errors)):
            what = f"reading '{where}'" if where else "reading the file"
            # A YAML error's text quotes the offending line of the stored document; its short
            # problem statement is enough.
            detail = getattr(exc, "problem", None) if isinstance(exc, yaml_errors) else None
            raise ResultFileError(
                f"the file is damaged or not laid out as bogie writes it: {what} failed "
                f"({type(exc).__name__}: {_excerpt(str(detail or exc), 120)}).",
                file=filename, field=where) from None


def _failing_node(traceback: Any) -> str | None:
    """Name of the innermost h5py dataset, group or attribute on a traceback's stack."""
    found = None
    while traceback is not None:
        frame_locals = traceback.tb_frame.f_locals
        owner = frame_locals.get("self")
        try:
            if isinstance(owner, (h5py.Dataset, h5py.Group)) and owner.id.valid:
                found = (owner.name or "").lstrip("/") or None
                key = frame_locals.get("name")
                if isinstance(owner, h5py.Group) and isinstance(key, str):
                    found = f"{found}/{key}" if found else key.lstrip("/")
            elif isinstance(owner, h5py.AttributeManager):
                key = frame_locals.get("name")
                if isinstance(key, str):
                    found = f"attribute {key}" + (f" of {found}" if found else "")
        except Exception:  # noqa: BLE001 - naming the node is best effort; the error is raised
            pass
        traceback = traceback.tb_next
    return found


def read_text(h5: h5py.File, name: str, path: str | Path) -> str:
    """A stored UTF-8 text document (e.g. ``scenario``) of a result file, checked.

    Raises
    ------
    ResultFileError
        If the dataset is missing, not a scalar string, or not UTF-8 text.
    """
    if name not in h5 or not isinstance(h5[name], h5py.Dataset) or h5[name].shape != ():
        raise ResultFileError(f"'{name}' is missing or not a stored text.", file=str(path),
                              field=name)
    value = h5[name][()]
    if isinstance(value, bytes):
        try:
            return value.decode("utf-8")
        except UnicodeDecodeError:
            raise ResultFileError(f"'{name}' is not UTF-8 text.", file=str(path),
                                  field=name) from None
    if isinstance(value, str):
        return value
    raise ResultFileError(f"'{name}' holds {type(value).__name__}, not text.", file=str(path),
                          field=name)


def read_stored_document(h5: h5py.File, name: str, path: str | Path) -> dict[str, Any]:
    """A stored YAML mapping (the validated ``scenario``) read with the safe input loader.

    Raises
    ------
    ResultFileError
        If the text is missing, not valid YAML (tags such as ``!!python/object`` are refused),
        beyond the input limits, or not a mapping.
    """
    from bogie_cli.errors import InputError
    from bogie_cli.io.yaml_files import parse_yaml

    text = read_text(h5, name, path)
    try:
        document = parse_yaml(text, file=path, field=name)
    except InputError as error:
        raise ResultFileError(error.message.replace("the text ", f"the stored {name} ", 1),
                              file=str(path), field=name) from None
    if document is None:
        return {}  # an empty text: a motion file written without a scenario
    if not isinstance(document, dict):
        raise ResultFileError(f"'{name}' is not a YAML mapping (found "
                              f"{type(document).__name__}).", file=str(path), field=name)
    return document


def read_array(h5: h5py.File | h5py.Group, name: str, path: str | Path,
               shape: tuple[int | None, ...] | None = None, kinds: str = "biuf") -> np.ndarray:
    """A dataset as an array, checked: present, of a numeric kind, of the expected shape.

    Parameters
    ----------
    h5 : h5py.File or h5py.Group
        Where ``name`` lives.
    name : str
        Dataset path.
    path : str or Path
        The file, for the message.
    shape : tuple, optional
        Expected shape; ``None`` entries match any length.
    kinds : str
        Allowed numpy dtype kinds (``"biuf"``: numbers and booleans).

    Raises
    ------
    ResultFileError
        Naming the file and the dataset.
    """
    node = h5.get(name)
    full = f"{h5.name.strip('/')}/{name}".strip("/")
    if not isinstance(node, h5py.Dataset):
        raise ResultFileError(f"'{full}' is missing or not a dataset.", file=str(path),
                              field=full)
    if node.dtype.kind not in kinds:
        raise ResultFileError(f"'{full}' holds {node.dtype} values, not numbers.",
                              file=str(path), field=full)
    if shape is not None and (node.ndim != len(shape) or any(
            s is not None and s != n for s, n in zip(shape, node.shape, strict=True))):
        expected = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ")"
        raise ResultFileError(f"'{full}' has shape {node.shape}, expected {expected}.",
                              file=str(path), field=full)
    return np.asarray(node[()])


@contextlib.contextmanager
def reading(path: str | Path, what: str = "the file") -> Iterator[None]:
    """Turn a library error raised while interpreting data read from ``path`` into one
    :class:`ResultFileError` (for summaries and plots computed after the file is closed).

    Readers check the datasets they can name (:func:`read_array`); this guard catches what is
    left, e.g. arrays that each look right but do not fit together.
    """
    from bogie_cli.errors import BogieError

    try:
        yield
    except BogieError:
        raise
    except _READ_ERRORS as error:
        raise ResultFileError(
            f"the contents of {what} do not fit together (damaged, or not written by this "
            f"bogie): {type(error).__name__}: {_excerpt(str(error), 120)}.",
            file=str(path)) from None
