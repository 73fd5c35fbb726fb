"""``bogie gsa`` (alias ``bogie sensitivity``): global sensitivity analysis commands.

    bogie gsa STUDY.yaml -o gsa.h5 [-j N] [--scheduler tcp://... | --scheduler-file F]
    bogie gsa all STUDY.yaml -o gsa.h5                                # the same, explicit
    bogie gsa plan STUDY.yaml -o plan.h5
    bogie gsa run plan.h5 --shard I/N -o part_I.h5
    bogie gsa merge part_*.h5 -o runs.h5 [--plan plan.h5]
    bogie gsa analyze runs.h5 -o gsa.h5 [--escalated runs_sobol.h5]
    bogie gsa escalate runs.h5 -o sobol_study.yaml     # M-DRM validation failed: the Sobol' stage
    bogie gsa top gsa.h5 --k K [--output NAME] [--as-study base.yaml -o follow_up.yaml]

A thin shell over :mod:`bogie_cli.studies.gsa_files` and :mod:`bogie_cli.studies.gsa`.
"""

from __future__ import annotations

from pathlib import Path

import typer
from typer.core import TyperGroup


class _DefaultToAll(TyperGroup):
    """Treat ``bogie gsa STUDY.yaml ...`` as ``bogie gsa all STUDY.yaml ...``."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["all", *args]
        return super().parse_args(ctx, args)

    def format_help(self, ctx, formatter):
        """The group's help, then the options of the shorthand (those of ``all``), so that
        ``bogie gsa --help`` shows the ``-o`` that ``bogie gsa STUDY.yaml -o gsa.h5`` takes."""
        super().format_help(ctx, formatter)
        shorthand = self.commands.get("all")
        if shorthand is None:
            return
        records = [record for param in shorthand.get_params(ctx)
                   if (record := param.get_help_record(ctx)) is not None
                   and "--help" not in record[0]]
        if records:
            formatter.write_paragraph()
            with formatter.section("Options of the shorthand `bogie gsa STUDY.yaml` "
                                   "(as `bogie gsa all`)"):
                formatter.write_dl(records)


gsa_app = typer.Typer(
    cls=_DefaultToAll,
    no_args_is_help=True,
    rich_markup_mode=None,
    help="Global sensitivity analysis (M-DRM, Sobol', Morris). `bogie gsa STUDY.yaml -o gsa.h5` "
    "runs plan, run, merge and analyze on one machine.",
)


def _planned_runs(plan: Path) -> int | None:
    """Runs in a plan file, for the progress total (None when it cannot be read yet)."""
    from bogie_cli.studies.gsa_files import Plan

    return Plan(plan).runs if plan.exists() else None


def _print_results(results: dict, runs: int | None = None) -> None:
    for label, result in results.items():
        if label.startswith("_"):
            continue
        typer.echo(f"{label}: mean {result['mean']:.6g}, variance {result['variance']:.6g}")
        if result.get("method"):
            typer.echo(f"  indices by {result['method']}"
                       + (f"; validation: {result['validation']}"
                          if result.get("validation") else ""))
        ranking = result["ranking"]
        names = list(result.get("names", []))
        for name in ranking[:10]:
            typer.echo(f"  {name}: " + _index_text(result, name, names))
    if runs is not None:
        typer.echo(f"{runs} runs")


def _index_text(result: dict, name: str, names: list[str]) -> str:
    position = names.index(name) if name in names else None
    if position is None:
        return ""
    return (f"S_i = {float(result['first_order'][position]):.4f}, "
            f"S_Ti = {float(result['total_order'][position]):.4f}")


def _with_names(results: dict, names: list[str]) -> dict:
    for label, result in results.items():
        if not label.startswith("_"):
            result["names"] = names
    return results


@gsa_app.command("all")
def all_command(
    study: Path = typer.Argument(..., help="GSA study YAML (kind: gsa)."),
    output: Path = typer.Option(Path("gsa.h5"), "-o", "--output", help="GSA result file."),
    jobs: int = typer.Option(1, "-j", "--jobs", min=1, help="Parallel worker processes."),
    scheduler: str = typer.Option(None, "--scheduler",
                                  help="Dask scheduler address tcp://host:port (default: local "
                                  "processes with -j)."),
    scheduler_file: Path = typer.Option(None, "--scheduler-file",
                                        help="Dask scheduler file (dask scheduler "
                                        "--scheduler-file)."),
    work_dir: Path = typer.Option(None, "--work-dir",
                                  help="Folder for plan/part/runs files (default <output>.work)."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or lines."),
    retry_failed: bool = typer.Option(False, "--retry-failed",
                                      help="Re-run the failed rows of a resumed study."),
) -> None:
    """Plan, run, merge and analyze a study on this machine (resumes an interrupted run)."""
    from bogie_cli.cli.common import announce_compile
    from bogie_cli.cli.progress import study_progress
    from bogie_cli.studies.gsa import load_gsa_study
    from bogie_cli.studies.gsa_files import run_study
    from bogie_cli.studies.preflight import check_study

    names = load_gsa_study(study).input_paths
    check_study(study)  # what every run will meet, before the plan is written
    work = work_dir if work_dir is not None else output.with_name(output.stem + ".work")
    if not quiet:
        announce_compile()
    with study_progress(f"gsa {study.name}", not quiet, lambda: _planned_runs(work / "plan.h5")):
        results = run_study(study, output, jobs=jobs, scheduler=scheduler,
                            scheduler_file=scheduler_file, work_dir=work_dir,
                            retry_failed=retry_failed)
    _print_results(_with_names(results, names), results.get("_runs"))
    typer.echo(f"wrote {output}")


@gsa_app.command("plan")
def plan_command(
    study: Path = typer.Argument(..., help="GSA study YAML (kind: gsa)."),
    output: Path = typer.Option(Path("plan.h5"), "-o", "--output", help="Plan file to write."),
) -> None:
    """Write the design table (every run: row, inputs, overrides, seed) and the study text."""
    from bogie_cli.studies.gsa_files import write_plan
    from bogie_cli.studies.preflight import check_study

    check_study(study)  # what every run will meet, before the plan is written
    info = write_plan(study, output)
    typer.echo(f"{info['method']}: {info['runs']} runs, {len(info['inputs'])} inputs, "
               f"outputs {', '.join(info['outputs'])}; plan {info['plan_hash'][:12]}")
    typer.echo(f"wrote {output}")


@gsa_app.command("run")
def run_command(
    plan: Path = typer.Argument(..., help="Plan file from `bogie gsa plan`."),
    output: Path = typer.Option(..., "-o", "--output", help="Part file (resumed if it exists)."),
    shard: str = typer.Option("0/1", "--shard", help="I/N: evaluate rows with index % N == I."),
    jobs: int = typer.Option(1, "-j", "--jobs", min=1, help="Parallel worker processes."),
    scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler tcp://host:port."),
    scheduler_file: Path = typer.Option(None, "--scheduler-file", help="Dask scheduler file."),
    batch_size: int = typer.Option(None, "--batch-size", min=1,
                                   help="Rows between two atomic rewrites of the part file."),
    max_rows: int = typer.Option(None, "--max-rows", min=0,
                                 help="Stop after this many new rows (time-boxed array task)."),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="Re-run failed rows."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar or lines."),
) -> None:
    """Evaluate one shard of a plan; rows already in the part file are skipped."""
    from bogie_cli.cli.common import announce_compile
    from bogie_cli.cli.progress import study_progress
    from bogie_cli.studies.gsa_files import parse_shard, run_shard

    index, count = parse_shard(shard)

    def expected() -> int | None:
        runs = _planned_runs(plan)
        shard_runs = None if runs is None else len(range(index, runs, count))
        return shard_runs if max_rows is None or shard_runs is None else min(shard_runs, max_rows)

    if not quiet:
        announce_compile()
    with study_progress(f"gsa run {plan.name} shard {shard}", not quiet, expected):
        info = run_shard(plan, output, (index, count), batch_size=batch_size,
                         max_rows=max_rows, retry_failed=retry_failed, jobs=jobs,
                         scheduler=scheduler, scheduler_file=scheduler_file)
    typer.echo(f"shard {shard}: {info['evaluated']} new rows, {info['done']}/{info['total']} "
               f"done, {info['failed']} failed")
    typer.echo(f"wrote {output}")


@gsa_app.command("merge")
def merge_command(
    parts: list[Path] = typer.Argument(..., help="Part files from `bogie gsa run`."),
    output: Path = typer.Option(Path("runs.h5"), "-o", "--output", help="Runs file to write."),
    plan: Path = typer.Option(None, "--plan", help="Plan file (default plan.h5 beside the parts)."),
) -> None:
    """Merge part files, checking every row is present exactly once and from the same plan."""
    from bogie_cli.studies.gsa_files import merge_parts

    info = merge_parts(parts, output, plan)
    typer.echo(f"{info['runs']} rows merged ({info['duplicates']} identical duplicates, "
               f"{info['failed']} failed)")
    typer.echo(f"wrote {output}")


@gsa_app.command("analyze")
def analyze_command(
    runs: Path = typer.Argument(..., help="Runs file from `bogie gsa merge`."),
    output: Path = typer.Option(Path("gsa.h5"), "-o", "--output", help="GSA result file."),
    escalated: Path = typer.Option(None, "--escalated",
                                   help="Merged runs of the Sobol' study written by `bogie gsa "
                                   "escalate` from these runs."),
) -> None:
    """Compute indices, ranking and warnings; write a bogie.gsa file."""
    from bogie_cli.studies.gsa_files import RUNS_FILETYPE, Plan, analyze_runs

    names = Plan(runs, RUNS_FILETYPE).inputs_names
    results = analyze_runs(runs, output, escalated_runs=escalated)
    _print_results(_with_names(results, names))
    typer.echo(f"wrote {output}")


@gsa_app.command("escalate")
def escalate_command(
    runs: Path = typer.Argument(..., help="Merged runs file of an M-DRM study with escalate: "
                                "[sobol]."),
    output: Path = typer.Option(..., "-o", "--output", help="Sobol' study YAML to write."),
) -> None:
    """Write the Sobol' study on the influential inputs when M-DRM's validation fails."""
    from bogie_cli.studies.gsa_files import write_escalated_study

    info = write_escalated_study(runs, output)
    if not info["needed"]:
        typer.echo("M-DRM validation passes for every output: no escalation needed")
        return
    typer.echo(f"outputs failing validation: {', '.join(info['failing'])}")
    typer.echo(f"Sobol' stage varies: {', '.join(info['vary'])}")
    typer.echo(f"wrote {output}")


@gsa_app.command("top")
def top_command(
    result: Path = typer.Argument(..., help="GSA result file (bogie.gsa)."),
    k: int = typer.Option(5, "--k", "-k", min=1, help="Number of parameters."),
    output: str = typer.Option(None, "--output", help="Rank by this output (default: largest "
                               "total index over all outputs)."),
    as_study: Path = typer.Option(None, "--as-study",
                                  help="Optimisation study (kind: optimize) used as template: "
                                  "write it with these variables to -o."),
    study_output: Path = typer.Option(None, "-o", "--study-output",
                                      help="Follow-up optimisation study to write (with "
                                      "--as-study)."),
) -> None:
    """Print the K most influential inputs as an optimisation `variables:` list (YAML).

    With --as-study BASE -o FOLLOW_UP.yaml, write BASE with these variables instead: a study
    `bogie optimize` runs directly.
    """
    from bogie_cli.errors import InputError
    from bogie_cli.studies.gsa import top_variables, variables_yaml

    if (as_study is None) != (study_output is None):
        raise InputError("--as-study and -o go together: the template study and the follow-up "
                         "study file to write.", field="as-study" if as_study is None else "o")
    if as_study is None:
        typer.echo(variables_yaml(top_variables(result, k, output)), nl=False)
        return
    from bogie_cli.studies.gsa_chain import write_follow_up_study

    info = write_follow_up_study(result, k, as_study, study_output, output)
    typer.echo(variables_yaml(info["variables"]), nl=False)
    typer.echo(f"wrote {study_output} (validated: kind optimize, "
               f"{len(info['study'].variables)} variables)")


@gsa_app.command("compare")
def compare_command(
    results: list[Path] = typer.Argument(..., help="Two or more GSA result files (bogie.gsa), "
                                         "e.g. two suspension configurations of one study."),
    output: str = typer.Option(None, "--output", help="Only this output label "
                               "(scenario/metric)."),
    top: int = typer.Option(8, "--top", min=1, help="Inputs per output (largest total index "
                            "in any file first)."),
) -> None:
    """Print the index tables of several GSA results side by side: per output, each file's
    total index S_T and rank of every input, with the method and validation of each table."""
    from rich.console import Console
    from rich.table import Table

    from bogie_cli.studies.gsa import compare_gsa

    names = [path.stem for path in results]
    console = Console(highlight=False, soft_wrap=True)
    for entry in compare_gsa(results, output, top):
        console.print(f"{entry['output']}", markup=False)
        for name, info in zip(names, entry["files"], strict=True):
            console.print(f"  {name}: mean {info['mean']:.4g}, variance {info['variance']:.4g}, "
                          f"indices by {info['method']}; {info['validation']}", markup=False)
        table = Table(box=None, pad_edge=False)
        table.add_column("input")
        for name in names:
            table.add_column(f"S_T {name}", justify="right")
            table.add_column("rank", justify="right")
        for row in entry["rows"]:
            cells = [row["input"]]
            for total, rank in zip(row["total_order"], row["rank"], strict=True):
                cells += ["-" if total != total else f"{total:.3f}", str(rank) if rank else "-"]
            table.add_row(*cells)
        console.print(table)


def register(app: typer.Typer) -> None:
    """Mount ``gsa`` and its long-form alias ``sensitivity`` on the root app."""
    app.add_typer(gsa_app, name="gsa")
    app.add_typer(gsa_app, name="sensitivity", help="Alias of `bogie gsa`.")
