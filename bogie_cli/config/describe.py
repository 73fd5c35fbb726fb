"""Describe a pydantic schema as rows of fields with units, bounds and defaults."""

from __future__ import annotations

import types
import typing
from typing import Any

import annotated_types
from pydantic import BaseModel, RootModel
from pydantic_core import PydanticUndefined

_BOUND_SYMBOLS = {
    annotated_types.Gt: ("gt", ">"),
    annotated_types.Ge: ("ge", ">="),
    annotated_types.Lt: ("lt", "<"),
    annotated_types.Le: ("le", "<="),
}


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """Pydantic model classes inside an annotation (unions, lists, Annotated)."""
    found: list[type[BaseModel]] = []
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    for arg in typing.get_args(annotation):
        found.extend(_models_in(arg))
    return found


def _type_name(annotation: Any) -> str:
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _type_name(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in typing.get_args(annotation))
    if origin is typing.Literal:
        return " | ".join(repr(a) for a in typing.get_args(annotation))
    if origin in (list, tuple, dict):
        inner = ", ".join(_type_name(a) for a in typing.get_args(annotation))
        return f"{origin.__name__}[{inner}]"
    if annotation is type(None):
        return "null"
    return getattr(annotation, "__name__", str(annotation))


def describe_model(model: type[BaseModel], prefix: str = "") -> list[dict[str, Any]]:
    """Flatten a model into rows ``{path, type, units, default, bounds, description}``.

    Nested models are expanded with dotted paths; each alternative of a discriminated union is
    expanded under a ``path[<tag>]`` label.
    """
    rows: list[dict[str, Any]] = []
    is_root_model = issubclass(model, RootModel)
    for name, field in model.model_fields.items():
        # A RootModel (e.g. the vehicle union) is transparent in YAML: its fields sit directly
        # under the parent's path, not under "root".
        path = prefix if is_root_model else (f"{prefix}.{name}" if prefix else name)
        extra = field.json_schema_extra if isinstance(field.json_schema_extra, dict) else {}
        bounds = []
        for item in field.metadata:
            for cls, (attr, symbol) in _BOUND_SYMBOLS.items():
                if isinstance(item, cls):
                    bounds.append(f"{symbol} {getattr(item, attr)}")
        default = field.default
        if default is PydanticUndefined and field.default_factory is None:
            default_text = "(required)"
        elif isinstance(default, BaseModel) or field.default_factory is not None:
            default_text = "(block)"
        else:
            default_text = repr(default)
        models = _models_in(field.annotation)
        if is_root_model:
            for sub in models:
                rows.extend(describe_model(sub, f"{path}[{_discriminator_tag(sub)}]"
                                           if len(models) > 1 else path))
            continue
        rows.append(
            {
                "path": path,
                "type": _type_name(field.annotation),
                "units": extra.get("units", ""),
                "default": default_text,
                "bounds": ", ".join(bounds),
                "description": field.description or "",
            }
        )
        if len(models) == 1:
            rows.extend(describe_model(models[0], path))
        else:
            for sub in models:
                tag = _discriminator_tag(sub)
                rows.extend(describe_model(sub, f"{path}[{tag}]"))
    return rows


def _discriminator_tag(model: type[BaseModel]) -> str:
    for key in ("model", "type", "kind", "law", "spectrum", "source", "method"):
        field = model.model_fields.get(key)
        if field is not None and typing.get_origin(field.annotation) is typing.Literal:
            return "|".join(str(a) for a in typing.get_args(field.annotation))
    return model.__name__
