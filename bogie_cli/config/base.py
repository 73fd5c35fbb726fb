"""Base classes for the pydantic input schema: frozen, strict, unit-carrying fields.

Every physical field is declared with :func:`quantity`, which records a machine-readable
``units`` string in the JSON schema (shown by ``bogie schema``) and ends the description with the
unit in brackets, as the style guide asks.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class StrictModel(BaseModel):
    """Frozen model that rejects unknown keys (a typo in YAML is an error, never ignored)."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


def quantity(
    default: Any = ...,
    *,
    units: str,
    description: str,
    **constraints: Any,
) -> Any:
    """Declare a physical schema field with its SI unit.

    Parameters
    ----------
    default : Any
        Default value in SI units, or ``...`` for a required field.
    units : str
        SI unit string, e.g. ``"N/m"``, ``"kg m^2"``, ``"1"`` for dimensionless.
    description : str
        What the field means; the unit is appended as ``[units]``.
    **constraints
        pydantic numeric constraints (``gt``, ``ge``, ``lt``, ``le``).
    """
    text = description.rstrip(".") + f" [{units}]"
    return Field(default, description=text, json_schema_extra={"units": units}, **constraints)
