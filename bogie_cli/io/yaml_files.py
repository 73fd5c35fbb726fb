"""YAML input files: safe loading, dotted-path overrides, and pydantic errors as user messages.

Every failure here raises :class:`bogie_cli.errors.InputError` naming the file and the field, so
the CLI can print one paragraph and exit with code 2.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from bogie_cli.errors import InputError

ModelT = TypeVar("ModelT", bound=BaseModel)


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping from ``path`` with ``yaml.safe_load``.

    Parameters
    ----------
    path : str or Path
        File to read.

    Returns
    -------
    dict
        The top-level mapping.

    Raises
    ------
    InputError
        If the file is missing, unreadable, not valid YAML, or not a mapping at the top level.
    """
    path = Path(path)
    if not path.exists():
        raise InputError("the file does not exist.", file=str(path))
    if path.is_dir():
        raise InputError("expected a YAML file but found a directory.", file=str(path))
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        message = f"the file cannot be read as UTF-8 text ({error})."
        raise InputError(message, file=str(path)) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(error, "problem", None) or str(error)
        raise InputError(f"the file is not valid YAML{where}: {problem}.", file=str(path)) from None
    if data is None:
        raise InputError("the file is empty; expected a YAML mapping.", file=str(path))
    if not isinstance(data, dict):
        raise InputError(
            f"expected a YAML mapping (key: value pairs) at the top level, found "
            f"{type(data).__name__}.",
            file=str(path),
        )
    return data


def parse_override(text: str) -> tuple[str, Any]:
    """Split a ``dotted.path=value`` override; the value is parsed as YAML (numbers, bools, lists).

    Raises
    ------
    InputError
        If there is no ``=`` or the path is empty.
    """
    if "=" not in text:
        raise InputError(f"override '{text}' must have the form dotted.path=value.", field=text)
    path, _, raw = text.partition("=")
    path = path.strip()
    if not path:
        raise InputError(f"override '{text}' has an empty path.", field=text)
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError:
        value = raw
    if isinstance(value, str):
        # YAML 1.1 reads "2e3" as text; a shell user means the number.
        try:
            value = float(value)
        except ValueError:
            pass
    return path, value


def _leaf_paths(node: Any, prefix: str = "") -> Iterable[str]:
    if isinstance(node, Mapping):
        for key, value in node.items():
            yield from _leaf_paths(value, f"{prefix}.{key}" if prefix else str(key))
    else:
        yield prefix


def resolve_path(document: Mapping[str, Any], path: str, file: str | None = None) -> str:
    """Return the full dotted path for ``path``.

    A path without dots that is not a top-level key is taken as a *leaf name*: if exactly one leaf
    of the document ends with that name, its full path is returned (so ``--set conicity=0.2``
    works wherever ``conicity`` sits).

    Raises
    ------
    InputError
        If a bare leaf name matches no leaf or several.
    """
    if "." in path or path in document:
        return path
    matches = [p for p in _leaf_paths(document) if p.split(".")[-1] == path]
    if len(matches) == 1:
        return matches[0]
    if not matches:
        raise InputError(
            f"no parameter named '{path}' in the document; give the full dotted path.",
            file=file,
            field=path,
        )
    raise InputError(
        f"parameter name '{path}' is ambiguous; it matches {', '.join(sorted(matches))}. "
        "Give the full dotted path.",
        file=file,
        field=path,
    )


def apply_overrides(
    document: Mapping[str, Any], overrides: Mapping[str, Any], file: str | None = None
) -> dict[str, Any]:
    """Return a deep copy of ``document`` with dotted-path overrides applied.

    Intermediate mappings that do not exist are created, so an override can set an optional
    block; the schema validation that follows rejects a path that is not a field.

    Parameters
    ----------
    document : Mapping
        Parsed YAML document.
    overrides : Mapping
        ``{"vehicle.primary.lateral.damping": 2.0e3, ...}`` (values in SI units).
    file : str, optional
        File name used in error messages.
    """
    result = copy.deepcopy(dict(document))
    for raw_path, value in overrides.items():
        path = resolve_path(result, raw_path, file)
        keys = path.split(".")
        node: Any = result
        for depth, key in enumerate(keys[:-1]):
            child = node.get(key) if isinstance(node, dict) else None
            if child is None:
                child = {}
                node[key] = child
            if not isinstance(child, dict):
                parent = ".".join(keys[: depth + 1])
                raise InputError(
                    f"cannot set '{path}': '{parent}' is a value, not a block.",
                    file=file,
                    field=path,
                )
            node = child
        node[keys[-1]] = value
    return result


def format_validation_error(error: ValidationError, file: str | None, prefix: str = "") -> str:
    """Turn a pydantic ``ValidationError`` into one paragraph naming each field."""
    parts = []
    for item in error.errors():
        loc = ".".join(str(p) for p in item.get("loc", ()) if not isinstance(p, int) or True)
        loc = (prefix + "." + loc) if prefix and loc else (prefix or loc)
        kind = item.get("type", "")
        message = item.get("msg", "invalid value")
        if kind == "extra_forbidden":
            message = "unknown key (check the spelling; `bogie schema` lists the fields)"
        elif kind == "missing":
            message = "required field is missing"
        given = item.get("input")
        shown = "" if kind in ("missing", "extra_forbidden") or isinstance(given, dict) else (
            f" (got {given!r})"
        )
        parts.append(f"field '{loc}': {message}{shown}")
    return "; ".join(parts) + "."


def validate_model(
    model: type[ModelT], data: Any, file: str | Path | None = None, prefix: str = ""
) -> ModelT:
    """Validate ``data`` against a pydantic model, raising :class:`InputError` on failure.

    Parameters
    ----------
    model : type
        pydantic model class.
    data : Any
        Parsed document.
    file : str or Path, optional
        Source file for the message.
    prefix : str
        Dotted prefix of ``data`` inside its file (e.g. ``"vehicle"``), for the field names.
    """
    try:
        return model.model_validate(data)
    except ValidationError as error:
        first = error.errors()[0] if error.errors() else {}
        loc = ".".join(str(p) for p in first.get("loc", ()))
        field = f"{prefix}.{loc}" if prefix and loc else (prefix or loc or None)
        file_text = None if file is None else str(file)
        raise InputError(format_validation_error(error, file_text, prefix), file=file_text,
                         field=field) from None


def dump_yaml(document: Mapping[str, Any]) -> str:
    """Serialise a document as block-style YAML with stable key order."""
    return yaml.safe_dump(dict(document), sort_keys=False, default_flow_style=False)
