"""Summaries of bogie HDF5 files for ``bogie inspect`` (simulation, optimisation, GSA)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bogie_cli.io.hdf5 import reading
from bogie_cli.results import DIMENSIONLESS, SimulationResult, SweepResult, open_result

#: Root attributes of a run shown in its summary.
RUN_ATTRIBUTES = ("scenario_name", "vehicle_model", "speed", "distance_run", "duration_run",
                  "time_step", "time_step_note")


def summarize_file(path: str | Path) -> dict[str, Any]:
    """Summarise any bogie file as a JSON-ready dict (read through :mod:`bogie_cli.results`).

    For a simulation the dict has ``filetype``, ``status``, ``message``, ``metrics`` (name ->
    number), ``units``, ``limits``, ``methods``, ``skipped`` (metric, group or ``"all"`` -> why
    it was not computed) and provenance attributes; a sweep gives its axes, counts and one row
    per design (``designs_table``); other studies the summary of their study module.
    """
    with open_result(path) as result:
        if isinstance(result, SimulationResult):
            return _simulation_summary(result)
        if isinstance(result, SweepResult):
            return _sweep_summary(result)
        filetype = result.filetype
    if filetype == "bogie.control":
        from bogie_cli.studies.control import format_control, summarize_control

        summary = summarize_control(path)
        summary.setdefault("file", str(path))
        summary["text"] = format_control(summary)
        return summary
    if filetype == "bogie.optimize" or filetype.startswith("bogie.gsa"):
        if filetype == "bogie.optimize":
            from bogie_cli.studies.optimize import summarize_optimize_study as summarize
        else:
            from bogie_cli.studies.gsa import summarize_gsa as summarize
        with reading(path):
            summary = summarize(path)
        summary.setdefault("file", str(path))
        summary.setdefault("filetype", filetype)
        return summary
    return {"file": str(path), "filetype": filetype, "status": result.status}


def _simulation_summary(result: SimulationResult) -> dict[str, Any]:
    attrs = result.attrs
    summary: dict[str, Any] = {
        "file": str(result.path),
        "filetype": result.filetype,
        "status": result.status,
        "message": str(attrs.get("message", "")),
        "created_utc": str(attrs.get("created_utc", "")),
        "software_version": str(attrs.get("software_version", "")),
    }
    for key in RUN_ATTRIBUTES:
        if key in attrs:
            summary[key] = attrs[key]
    metrics = result.metrics
    summary["metrics"] = {name: metric.value for name, metric in metrics.items()}
    summary["units"] = {name: metric.units for name, metric in metrics.items()}
    summary["limits"] = {name: metric.limit for name, metric in metrics.items()
                         if metric.limit is not None}
    summary["methods"] = {name: metric.method for name, metric in metrics.items()}
    summary["skipped"] = dict(result.skipped)
    return summary


#: Metric columns of a sweep's design table in ``bogie inspect`` (every one is in the file).
SWEEP_COLUMNS = ("comfort.nmv", "safety.track_shift_force", "safety.derailment_quotient",
                 "safety.stability_rms", "wear.energy_rms")


def _sweep_summary(result: SweepResult) -> dict[str, Any]:
    import math

    data = result.data
    frame = result.to_pandas("archive")
    units = frame.attrs.get("units", {})
    shown = [name for name in SWEEP_COLUMNS if name in data["metric_names"]] or list(
        data["metric_names"])
    rows = []
    for row in range(len(frame)):
        record: dict[str, Any] = {"design": row}
        for path in data["paths"]:
            value = frame[path].iloc[row]
            record[path] = value.item() if hasattr(value, "item") else value
        record["status"] = data["status"][row]
        for name in shown:
            value = float(frame[name].iloc[row])
            unit = units.get(name, "")
            unit = "-" if unit.strip() in DIMENSIONLESS else unit
            record[f"{name} [{unit}]"] = value if math.isfinite(value) else "-"
        rows.append(record)
    counts = {s: data["status"].count(s) for s in ("ok", "failed", "pending")}
    return {
        "file": str(result.path),
        "filetype": result.filetype,
        "status": data["file_status"],
        "scenario_file": data["scenario_file"],
        "designs": len(data["status"]),
        "counts": counts,
        "axes": [{"path": p, "units": u} for p, u in zip(data["paths"], data["axis_units"],
                                                        strict=True)],
        "designs_table": rows,
        "failures": {str(row): data["reason"][row] for row in range(len(data["status"]))
                     if data["status"][row] == "failed"},
    }


def format_summary(summary: dict[str, Any]) -> str:
    """Human-readable text of :func:`summarize_file`'s result."""
    if "text" in summary and "metrics" not in summary:
        return str(summary["text"])
    lines = [f"{summary.get('file', '')}: {summary.get('filetype', '')}"]
    lines.append(f"  status: {summary.get('status', '')}")
    if summary.get("message"):
        lines.append(f"  message: {summary['message']}")
    for key in ("scenario_name", "vehicle_model", "speed", "distance_run", "duration_run"):
        if key in summary:
            lines.append(f"  {key}: {summary[key]}")
    metrics = summary.get("metrics", {})
    if metrics:
        width = max(len(name) for name in metrics)
        lines.append("  metrics:")
        for name, value in metrics.items():
            units = summary.get("units", {}).get(name, "")
            limit = summary.get("limits", {}).get(name)
            text = f"    {name:<{width}}  {value:12.5g} {units}"
            if limit is not None:
                verdict = "ok" if value <= limit else "EXCEEDS LIMIT"
                text += f"   (limit {limit:.5g} {units}: {verdict})"
            lines.append(text)
    skipped = summary.get("skipped") or {}
    if skipped:
        lines.append("  skipped (not computed):")
        for name, why in skipped.items():
            lines.append(f"    {name}: {why}")
    for key, value in summary.items():
        if key not in {"file", "filetype", "status", "message", "metrics", "units", "limits",
                       "methods", "scenario_name", "vehicle_model", "speed", "distance_run",
                       "duration_run", "created_utc", "software_version", "skipped"}:
            lines.append(f"  {key}: {value}")
    return "\n".join(lines)
