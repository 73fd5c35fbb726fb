"""``bogie inspect FILE [--json]``: metrics, units, limits and status of a result or study file."""

from __future__ import annotations

from pathlib import Path

import typer

from bogie_cli.cli.common import echo_json


def register(app: typer.Typer) -> None:
    """Add the ``inspect`` command."""

    @app.command("inspect")
    def inspect(
        file: Path = typer.Argument(..., help="A bogie HDF5 file (simulation, optimize or gsa)."),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    ) -> None:
        """Print the metrics of a result file with their units, limits and the run status."""
        from bogie_cli.inspection import format_summary, summarize_file

        summary = summarize_file(file)
        if as_json:
            echo_json(summary)
        else:
            typer.echo(format_summary(summary))
