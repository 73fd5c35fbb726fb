"""Entry point of the ``bogie`` command: mounts one typer module per command.

Errors are mapped to exit codes here and only here: :class:`bogie_cli.errors.BogieError`
subclasses print one paragraph to stderr (no traceback) and exit with their ``exit_code``
(2 for bad input, 3 for a diverged simulation).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys

# pydantic looks for plugins (the "pydantic" entry points of every installed distribution)
# when it builds its first validator, here typer's argument adapters: 10-17 ms of every
# command, for plugins that bogie's schema never uses. A user's own setting is kept.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

import typer  # noqa: E402

from bogie_cli.errors import BogieError  # noqa: E402

#: Command modules in ``bogie_cli.cli``, each with ``register(app)``; listed in help order.
COMMAND_MODULES = (
    "simulate",
    "post",
    "validate",
    "schema",
    "inspect", "export",
    "report", "plot",
    "stability",
    "contact",
    "creep",
    "wear",
    "optimize",
    "gsa",
    "sweep", "compare",
    "control",
)

#: Help texts are printed as written. Rich markup would read a unit in brackets, ``[m/s]``, as a
#: style tag and delete it; with markup off nothing in a help string is interpreted, so no
#: escaping has to be remembered in each command module (``tests/cli/test_help_texts.py``).
HELP_MARKUP = None

app = typer.Typer(
    name="bogie",
    help="Railway vehicle (bogie) dynamics design studies. SI units inside.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=HELP_MARKUP,
)


def _print_version(value: bool) -> None:
    if value:
        from bogie_cli import __version__

        typer.echo(f"bogie {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", is_eager=True, callback=_print_version,
                                 help="Print the version of bogie and exit."),
) -> None:
    """Railway vehicle (bogie) dynamics design studies."""


def _mount_commands() -> None:
    for name in COMMAND_MODULES:
        module_name = f"bogie_cli.cli.{name}"
        if importlib.util.find_spec(module_name) is None:
            continue
        importlib.import_module(module_name).register(app)


_mount_commands()


def _click_exception_types() -> tuple[tuple[type, ...], tuple[type, ...]]:
    """Click's exception classes: recent typer releases parse with their own bundled copy of
    click (``typer._click``), whose classes are not those of an installed ``click``."""
    import click

    click_error: list[type] = [click.exceptions.ClickException]
    usage_error: list[type] = [click.exceptions.UsageError]
    try:
        from typer._click import exceptions as bundled
    except ImportError:
        pass
    else:
        click_error.append(bundled.ClickException)
        usage_error.append(bundled.UsageError)
    return tuple(click_error), tuple(usage_error)


def run(argv: list[str] | None = None) -> None:
    """Run the CLI, turning :class:`BogieError` into a message and an exit code."""
    try:
        # With standalone_mode=False click returns the code of ``typer.Exit`` instead of exiting.
        returned = app(args=argv, standalone_mode=False)
    except BogieError as error:
        typer.echo(f"bogie: {error}", err=True)
        sys.exit(error.exit_code)
    except SystemExit:
        raise
    except KeyboardInterrupt:
        typer.echo("bogie: interrupted", err=True)
        sys.exit(130)
    except Exception as error:  # click usage errors arrive here with standalone_mode=False
        click_error, usage_error = _click_exception_types()
        if isinstance(error, click_error):
            error.show()
            sys.exit(2 if isinstance(error, usage_error) else error.exit_code)
        raise
    sys.exit(returned if isinstance(returned, int) else 0)


def main() -> None:
    """Console entry point (``bogie``, ``python -m bogie_cli.cli.main``): :func:`run`, then leave
    the process without the interpreter's teardown.

    Freeing every module of numba, scipy and h5py at exit costs about 0.3 s per command (a
    quarter of a warm ``bogie simulate``, paid again by every array task of a cluster study) and
    does nothing a finished command needs: result files are closed and renamed inside the
    command, worker pools and Dask clients are closed by the runner's ``finally``. So once the
    command has returned, the standard streams are flushed and the process ends with
    ``os._exit``. ``run`` itself exits normally, for callers in the same process (tests).
    """
    import os

    try:
        run()
    except SystemExit as stop:
        code = stop.code
    else:  # pragma: no cover - run always exits
        code = 0
    if code is not None and not isinstance(code, int):
        print(code, file=sys.stderr)
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe (bogie ... | head): nothing left to say
            pass
    os._exit(code or 0)


if __name__ == "__main__":
    main()
