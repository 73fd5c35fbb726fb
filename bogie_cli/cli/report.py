"""``bogie report FILE -o DIR``: PNG plots and a short summary of a result or study file."""

from __future__ import annotations

from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    """Add the ``report`` command."""

    @app.command("report")
    def report(
        file: Path = typer.Argument(..., help="A bogie HDF5 file (simulation, optimize or gsa)."),
        out_dir: Path = typer.Option(..., "-o", "--output", help="Folder for the plots."),
    ) -> None:
        """Write plots (PNG) and summary.txt for a result file."""
        from bogie_cli.reporting import write_report

        written = write_report(file, out_dir)
        for plot in written["plots"]:
            typer.echo(f"wrote {plot}")
        typer.echo(f"wrote {written['summary']}")
