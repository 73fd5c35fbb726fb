"""File-based GSA workflow for clusters: plan -> run (sharded) -> merge -> analyze.

A plain SLURM array needs no service (``examples/slurm/gsa_array.sbatch``)::

    bogie gsa plan STUDY.yaml -o plan.h5                  # design table + study text
    bogie gsa run plan.h5 --shard $I/$N -o part_$I.h5     # rows with index % N == I
    bogie gsa merge part_*.h5 -o runs.h5                  # every row exactly once, same plan
    bogie gsa analyze runs.h5 -o gsa.h5                   # indices, ranking, warnings

An M-DRM study with ``escalate: [sobol]`` whose validation fails adds a second stage, an ordinary
Sobol' study written by ``bogie gsa escalate runs.h5 -o sobol.yaml`` and run the same way
(plan / run / merge), then ``bogie gsa analyze runs.h5 --escalated sobol_runs.h5 -o gsa.h5``;
``bogie gsa STUDY`` does both stages on one machine (:mod:`bogie_cli.studies.escalation`).

Files (HDF5, written atomically with :func:`bogie_cli.io.hdf5.atomic_h5`):

- ``bogie.gsa_plan``: attrs ``plan_hash`` (SHA-256 of the study text and the design table),
  ``method``, ``runs``, ``study_directory``; ``study`` (YAML text), ``inputs`` (paths),
  ``outputs`` (labels), ``scenarios`` (absolute paths), ``design/row``, ``design/inputs`` [SI],
  ``design/seed`` (-1 = none), ``design/overrides`` (JSON text per row).
- ``bogie.gsa_part``: attrs ``plan_hash``, ``shard_index``, ``shard_count``; ``row``, ``values``
  (rows, scenarios, outputs), ``status`` (``ok`` / ``failed``), ``reason``. Rewritten atomically
  after every batch, so a killed array task loses at most one batch and simply reruns: rows
  already in the file are skipped. ``gsa run`` holds the file's write lock
  (:func:`bogie_cli.io.hdf5.write_lock`) from reading it to its last rewrite and refuses a part
  written by another shard or plan, so two shards given one ``-o`` cannot lose each other's rows.
- ``bogie.gsa_runs``: the plan content plus ``values``, ``status`` and ``reason`` for every row.
- ``bogie.gsa``: the analysis (see :func:`write_analysis`).
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

import h5py
import numpy as np

from bogie_cli.config.gsa import MdrmMethod
from bogie_cli.errors import InputError, ResultFileError
from bogie_cli.io.hdf5 import (
    atomic_h5,
    check_output_path,
    open_result,
    write_dataset,
    write_header,
    write_lock,
    write_text,
)
from bogie_cli.studies import escalation
from bogie_cli.studies.gsa import (
    GSA_FILETYPE,
    RowResults,
    analyze_design,
    build_design,
    evaluate_rows,
    load_gsa_study,
    output_labels,
    study_from_text,
)

PLAN_FILETYPE = "bogie.gsa_plan"
PART_FILETYPE = "bogie.gsa_part"
RUNS_FILETYPE = "bogie.gsa_runs"

_TEXT = h5py.string_dtype("utf-8")


def _strings(group: h5py.Group, name: str, items: Sequence[str]) -> None:
    group.create_dataset(name, data=np.array(list(items), dtype=object), dtype=_TEXT)


def _read_strings(dataset) -> list[str]:
    return [str(item) for item in dataset.asstr()[()]]


def plan_hash(study_text: str, inputs: np.ndarray) -> str:
    """SHA-256 identifying a plan: the study text and the exact design table."""
    digest = hashlib.sha256(study_text.encode("utf-8"))
    digest.update(np.ascontiguousarray(inputs, dtype="<f8").tobytes())
    return digest.hexdigest()


# ----------------------------------------------------------------------------------------------
# plan


def write_plan(study_path: str | Path, output: str | Path) -> dict:
    """Validate a study and write its design table (``bogie gsa plan``).

    Parameters
    ----------
    study_path : str or Path
        Study YAML file.
    output : str or Path
        Plan file to write.

    Returns
    -------
    dict
        ``runs``, ``method``, ``plan_hash``, ``inputs``, ``outputs``.
    """
    study_path = Path(study_path)
    study = load_gsa_study(study_path)
    text = study_path.read_text(encoding="utf-8")
    design = build_design(study)
    scenarios = study.scenario_entries(study_path.parent)
    if scenarios:
        # Validate every input path against the scenario schema now, before an array is
        # submitted: a typo would otherwise fail every run on the cluster.
        from bogie_cli.config.scenario import load_scenario
        from bogie_cli.studies.gsa import row_overrides

        for _, path, overrides in scenarios:
            load_scenario(path, {**overrides, **row_overrides(study, design.inputs[0])},
                          study.seed)
    labels = output_labels(study, [name for name, _, _ in scenarios])
    digest = plan_hash(text, design.inputs)
    seed = -1 if study.seed is None else int(study.seed)
    with atomic_h5(output) as h5:
        write_header(h5, PLAN_FILETYPE, "planned")
        _write_plan_content(h5, study, text, design.inputs, scenarios, labels, digest, seed,
                            str(study_path.parent.resolve()), design.method)
    return {"runs": design.runs, "method": design.method, "plan_hash": digest,
            "inputs": study.input_paths, "outputs": labels}


def _write_plan_content(h5, study, text, inputs, scenarios, labels, digest, seed, directory,
                        method) -> None:
    h5.attrs["plan_hash"] = digest
    h5.attrs["method"] = method
    h5.attrs["runs"] = int(inputs.shape[0])
    h5.attrs["study_directory"] = directory
    write_text(h5, "study", text)
    _strings(h5, "inputs", study.input_paths)
    _strings(h5, "outputs", labels)
    _strings(h5, "output_metrics", study.output_names)
    _strings(h5, "scenarios", [str(path) for _, path, _ in scenarios])
    _strings(h5, "scenario_names", [name for name, _, _ in scenarios])
    _strings(h5, "scenario_overrides", [json.dumps(over) for _, _, over in scenarios])
    group = h5.create_group("design")
    write_dataset(group, "row", np.arange(inputs.shape[0], dtype=np.int64), "1", "run index")
    write_dataset(group, "inputs", inputs, "SI",
                  "input vector of every run, columns in the order of /inputs")
    write_dataset(group, "seed", np.full(inputs.shape[0], seed, dtype=np.int64), "1",
                  "seed passed to the run (-1: none); common random numbers over rows")
    paths = study.input_paths
    overrides = [json.dumps(dict(zip(paths, map(float, row), strict=True))) for row in inputs]
    _strings(group, "overrides", overrides)


class Plan:
    """A plan file read back into memory."""

    def __init__(self, path: str | Path, filetype: str = PLAN_FILETYPE):
        self.path = Path(path)
        with open_result(self.path, filetype) as h5:
            self.hash = str(h5.attrs["plan_hash"])
            self.method = str(h5.attrs["method"])
            self.runs = int(h5.attrs["runs"])
            self.study_directory = str(h5.attrs["study_directory"])
            self.text = h5["study"].asstr()[()]
            self.inputs_names = _read_strings(h5["inputs"])
            self.labels = _read_strings(h5["outputs"])
            self.metrics = _read_strings(h5["output_metrics"])
            self.scenarios = [
                (name, Path(path), json.loads(over)) for name, path, over in zip(
                    _read_strings(h5["scenario_names"]), _read_strings(h5["scenarios"]),
                    _read_strings(h5["scenario_overrides"]), strict=True)]
            self.inputs = h5["design/inputs"][()]
            self.seeds = h5["design/seed"][()]
        self.study = study_from_text(self.text, file=str(self.path))


# ----------------------------------------------------------------------------------------------
# run


def parse_shard(text: str) -> tuple[int, int]:
    """Parse ``"I/N"`` into ``(I, N)`` with 0 <= I < N.

    Raises
    ------
    InputError
        If the text is not of that form.
    """
    try:
        index_text, count_text = text.split("/")
        index, count = int(index_text), int(count_text)
    except ValueError:
        raise InputError(f"--shard must be I/N with integers (e.g. 0/4), got '{text}'.",
                         field="shard") from None
    if count < 1 or not 0 <= index < count:
        raise InputError(f"--shard I/N needs 0 <= I < N, got '{text}'.", field="shard")
    return index, count


def shard_rows(runs: int, index: int, count: int) -> np.ndarray:
    """Rows of shard ``index`` of ``count``: those with row % count == index."""
    return np.arange(index, runs, count, dtype=np.int64)


def _read_part(path: Path, plan: Plan, shard: tuple[int, int] | None = None
               ) -> RowResults | None:
    """A part file's rows; with ``shard``, refuse a part that another shard wrote."""
    if not path.exists():
        return None
    with open_result(path, PART_FILETYPE) as h5:
        if str(h5.attrs["plan_hash"]) != plan.hash:
            raise InputError("this part file belongs to another plan (plan hash differs); "
                             "delete it or choose another -o.", file=str(path))
        results = RowResults(h5["row"][()], h5["values"][()], _read_strings(h5["status"]),
                             _read_strings(h5["reason"]))
        if shard is None:
            return results
        try:
            stored = (int(h5.attrs["shard_index"]), int(h5.attrs["shard_count"]))
        except (KeyError, TypeError, ValueError):
            stored = None
    index, count = shard
    foreign = np.setdiff1d(results.rows, shard_rows(plan.runs, index, count))
    if stored != (index, count) or foreign.size:
        held = "no shard label" if stored is None else f"shard {stored[0]}/{stored[1]}"
        raise InputError(f"this part file holds {held} of the plan ({len(results.rows)} rows), "
                         f"not shard {index}/{count}; give each shard its own -o (e.g. "
                         f"part_{index}.h5), or delete the file to start that shard again.",
                         file=str(path), field="shard")
    return results


def _write_part(path: Path, plan: Plan, index: int, count: int, results: RowResults) -> None:
    with atomic_h5(path) as h5:
        complete = len(results.rows) == len(shard_rows(plan.runs, index, count))
        write_header(h5, PART_FILETYPE, "complete" if complete else "partial")
        h5.attrs["plan_hash"] = plan.hash
        h5.attrs["shard_index"] = index
        h5.attrs["shard_count"] = count
        write_dataset(h5, "row", results.rows, "1", "design row index")
        write_dataset(h5, "values", results.values, "SI",
                      "output values (rows, scenarios, metrics); NaN for a failed run")
        _strings(h5, "status", results.status)
        _strings(h5, "reason", results.reasons)


def _concat(a: RowResults | None, b: RowResults, n_scen: int, n_out: int) -> RowResults:
    if a is None:
        return b
    return RowResults(np.concatenate([a.rows, b.rows]),
                      np.concatenate([a.values.reshape(-1, n_scen, n_out),
                                      b.values.reshape(-1, n_scen, n_out)]),
                      a.status + b.status, a.reasons + b.reasons)


def run_shard(
    plan_path: str | Path,
    output: str | Path,
    shard: tuple[int, int] = (0, 1),
    batch_size: int | None = None,
    max_rows: int | None = None,
    retry_failed: bool = False,
    jobs: int = 1,
    scheduler: str | None = None,
    scheduler_file: str | Path | None = None,
) -> dict:
    """Evaluate one shard of a plan (``bogie gsa run``), resuming an existing part file.

    Parameters
    ----------
    plan_path : str or Path
        Plan file.
    output : str or Path
        Part file; rows already in it are skipped (idempotent rerun after preemption).
    shard : tuple of int
        ``(I, N)``: evaluate rows with index % N == I.
    batch_size : int, optional
        Rows evaluated between two atomic rewrites of the part file; default all remaining rows
        of a problem study (vectorised) and ``jobs`` rows of a scenario study [1].
    max_rows : int, optional
        Stop after this many new rows (a time-boxed array task; the rest run on the next call) [1].
    retry_failed : bool
        Re-evaluate rows recorded as failed.
    jobs : int
        Parallel worker processes for scenario rows [1].
    scheduler : str, optional
        Dask scheduler address (``tcp://host:8786``); default local processes.
    scheduler_file : str or Path, optional
        Dask scheduler file written by ``dask scheduler --scheduler-file``.

    Returns
    -------
    dict
        ``evaluated`` (new rows this call), ``done``, ``total`` (rows of the shard), ``failed``.
    """
    plan = Plan(plan_path)
    output = check_output_path(output)
    # The lock is held from reading the part to its last rewrite: two runs with one -o would
    # otherwise both start from the same rows and the later rewrite would drop the other's.
    with write_lock(output):
        return _run_shard_locked(plan, output, shard, batch_size, max_rows, retry_failed, jobs,
                                 scheduler, scheduler_file)


def _run_shard_locked(plan, output, shard, batch_size, max_rows, retry_failed, jobs, scheduler,
                      scheduler_file) -> dict:
    index, count = shard
    wanted = shard_rows(plan.runs, index, count)
    existing = _read_part(output, plan, shard)
    n_scen, n_out = max(len(plan.scenarios), 1), len(plan.metrics)
    if existing is not None and retry_failed:
        keep = [k for k, s in enumerate(existing.status) if s == "ok"]
        existing = RowResults(existing.rows[keep], existing.values[keep],
                              [existing.status[k] for k in keep],
                              [existing.reasons[k] for k in keep])
    done = set() if existing is None else set(int(r) for r in existing.rows)
    todo = np.array([r for r in wanted if int(r) not in done], dtype=np.int64)
    if max_rows is not None:
        todo = todo[: max(int(max_rows), 0)]
    if batch_size is None:
        batch_size = len(todo) if plan.study.problem is not None else max(jobs, 1)
    batch_size = max(int(batch_size), 1)
    evaluated = 0
    runner = None
    if plan.study.problem is None:
        from bogie_cli.studies.runner import make_runner

        runner = make_runner(jobs, scheduler, scheduler_file)
    try:
        if existing is None or len(todo) == 0:
            # Always leave a file behind, so an empty shard still merges.
            results = existing or RowResults(np.zeros(0, np.int64),
                                             np.zeros((0, n_scen, n_out)), [], [])
            _write_part(output, plan, index, count, results)
            existing = results
        for start in range(0, len(todo), batch_size):
            batch = todo[start:start + batch_size]
            new = evaluate_rows(plan.study, plan.scenarios, batch, plan.inputs[batch],
                                plan.seeds[batch], runner)
            existing = _concat(existing, new, n_scen, n_out)
            _write_part(output, plan, index, count, existing)
            evaluated += len(batch)
    finally:
        if runner is not None:
            runner.close()
    failed = sum(1 for s in existing.status if s != "ok")
    return {"evaluated": evaluated, "done": len(existing.rows), "total": len(wanted),
            "failed": failed}


# ----------------------------------------------------------------------------------------------
# merge


def merge_parts(parts: Sequence[str | Path], output: str | Path, plan_path: str | Path | None = None
                ) -> dict:
    """Merge part files into one runs file (``bogie gsa merge``).

    Checks that every part has the same plan hash, that duplicated rows carry identical results,
    and that every row of the plan is present exactly once.

    Parameters
    ----------
    parts : sequence of str or Path
        Part files.
    output : str or Path
        Runs file to write.
    plan_path : str or Path, optional
        Plan file; default: ``plan.h5`` beside the first part, else the plan named by the parts'
        hash must be given.

    Raises
    ------
    InputError
        On mixed plans, conflicting duplicates or missing rows (the message says which).
    """
    if not parts:
        raise InputError("give at least one part file to merge.", field="parts")
    parts = [Path(p) for p in parts]
    hashes = {}
    for part in parts:
        with open_result(part, PART_FILETYPE) as h5:
            hashes[part] = str(h5.attrs["plan_hash"])
    if len(set(hashes.values())) != 1:
        groups = {}
        for part, digest in hashes.items():
            groups.setdefault(digest[:12], []).append(part.name)
        raise InputError("the part files come from different plans (plan hash): "
                         + "; ".join(f"{k}: {', '.join(v)}" for k, v in groups.items()) + ".",
                         field="parts")
    if plan_path is None:
        plan_path = parts[0].parent / "plan.h5"
        if not plan_path.exists():
            raise InputError(f"no plan file given and '{plan_path}' does not exist; pass --plan.",
                             field="plan")
    plan = Plan(plan_path)
    if plan.hash != next(iter(hashes.values())):
        raise InputError("the part files do not belong to this plan (plan hash differs).",
                         file=str(plan_path))
    n_scen, n_out = max(len(plan.scenarios), 1), len(plan.metrics)
    values = np.full((plan.runs, n_scen, n_out), np.nan)
    status = [""] * plan.runs
    reasons = [""] * plan.runs
    seen = np.zeros(plan.runs, dtype=bool)
    duplicates = 0
    for part in parts:
        results = _read_part(part, plan)
        for k, row in enumerate(results.rows):
            row = int(row)
            if row < 0 or row >= plan.runs:
                raise InputError(f"row {row} is outside the plan (0..{plan.runs - 1}).",
                                 file=str(part))
            if seen[row]:
                same = (np.array_equal(values[row], results.values[k], equal_nan=True)
                        and status[row] == results.status[k])
                if not same:
                    raise InputError(f"row {row} appears twice with different results; remove "
                                     "the stale part file.", file=str(part))
                duplicates += 1
                continue
            seen[row] = True
            values[row] = results.values[k]
            status[row] = results.status[k]
            reasons[row] = results.reasons[k]
    missing = np.flatnonzero(~seen)
    if missing.size:
        shown = ", ".join(str(r) for r in missing[:10]) + (" ..." if missing.size > 10 else "")
        raise InputError(f"the parts are incomplete: {missing.size} of {plan.runs} rows missing "
                         f"(rows {shown}); rerun the shards that hold them.", field="parts")
    with atomic_h5(output) as h5:
        failed = sum(1 for s in status if s != "ok")
        write_header(h5, RUNS_FILETYPE, "complete" if failed == 0 else "failed_runs")
        _write_plan_content(h5, plan.study, plan.text, plan.inputs, plan.scenarios, plan.labels,
                            plan.hash, int(plan.seeds[0]) if plan.runs else -1,
                            plan.study_directory, plan.method)
        write_dataset(h5, "values", values, "SI",
                      "output values (rows, scenarios, metrics); NaN for a failed run")
        _strings(h5, "status", status)
        _strings(h5, "reason", reasons)
    return {"runs": plan.runs, "duplicates": duplicates, "failed": failed}


# ----------------------------------------------------------------------------------------------
# analyze


def _analyze_stage(runs_path: str | Path) -> tuple[Plan, object, dict]:
    """Indices of one runs file with the study's own method (no escalation yet)."""
    runs = Plan(runs_path, RUNS_FILETYPE)
    with open_result(runs_path, RUNS_FILETYPE) as h5:
        values = h5["values"][()]
        status = _read_strings(h5["status"])
        reasons = _read_strings(h5["reason"])
    failed = [k for k, s in enumerate(status) if s != "ok"]
    if failed:
        shown = "; ".join(f"row {k}: {reasons[k]}" for k in failed[:5])
        raise ResultFileError(f"{len(failed)} run(s) failed, so the indices are undefined "
                              f"({shown}); fix the inputs' ranges or rerun with --retry-failed.",
                              file=str(runs_path))
    design = build_design(runs.study)
    if design.inputs.shape != runs.inputs.shape or not np.array_equal(design.inputs, runs.inputs):
        raise ResultFileError("the design rebuilt from the stored study differs from the stored "
                              "design table (different software version?).", file=str(runs_path))
    return runs, design, analyze_design(runs.study, design, values, runs.labels)


def _escalation_text(runs: Plan, design, results: dict) -> str | None:
    return escalation.escalated_study_text(
        runs.study, runs.text, runs.study_directory, results,
        design.mdrm_design.cut_point if design.mdrm_design is not None else None, runs.hash)


def write_escalated_study(runs_path: str | Path, output: str | Path) -> dict:
    """Write the Sobol' study an M-DRM runs file escalates to (``bogie gsa escalate``).

    Parameters
    ----------
    runs_path : str or Path
        Merged runs file of an M-DRM study with ``escalate: [.., sobol]``.
    output : str or Path
        Study YAML to write (only when escalation is needed).

    Returns
    -------
    dict
        ``needed`` (bool), ``vary`` (input paths), ``failing`` (output labels).
    """
    runs, design, results = _analyze_stage(runs_path)
    method = runs.study.method
    if not isinstance(method, MdrmMethod) or "sobol" not in method.escalate:
        raise InputError("this study does not escalate to Sobol' (its method is not mdrm with "
                         "escalate: [sobol]).", file=str(runs_path), field="method.escalate")
    failing = [label for label, r in results.items() if escalation.needs_escalation(r, method)]
    text = _escalation_text(runs, design, results)
    if text is None:
        return {"needed": False, "vary": [], "failing": failing}
    _write_text_atomically(Path(output), text)
    from bogie_cli.io.yaml_files import parse_yaml

    return {"needed": True, "vary": parse_yaml(text, file=output)["method"]["vary"],
            "failing": failing}


def _write_text_atomically(path: Path, text: str) -> None:
    import os
    import tempfile

    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            stream.write(text)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def analyze_runs(runs_path: str | Path, output: str | Path, warn_stream="stderr",
                 escalated_runs: str | Path | None = None) -> dict:
    """Compute the indices from a runs file and write a ``bogie.gsa`` file.

    Parameters
    ----------
    runs_path : str or Path
        Merged runs file.
    output : str or Path
        GSA result file to write.
    warn_stream : file-like, "stderr" or None
        Where M-DRM trust warnings are printed (the current ``sys.stderr`` by default); None for
        silence.
    escalated_runs : str or Path, optional
        Merged runs file of the escalated Sobol' study (from ``bogie gsa escalate``); it must be
        the study this M-DRM analysis escalates to.

    Returns
    -------
    dict
        ``{label: final table}`` as from :func:`bogie_cli.studies.escalation.compose`.
    """
    runs, design, results = _analyze_stage(runs_path)
    expected = _escalation_text(runs, design, results)
    pending = []
    escalated = None
    extra: dict = {}
    if escalated_runs is not None:
        other, _, other_results = _analyze_stage(escalated_runs)
        if expected is None or other.text != expected:
            raise InputError("these runs are not the Sobol' study this M-DRM analysis escalates "
                             "to; write it with `bogie gsa escalate` from the same M-DRM runs.",
                             file=str(escalated_runs))
        escalated = (other.study, other_results)
        extra = {"escalated_runs": other.runs, "escalated_plan_hash": other.hash}
    elif expected is not None:
        pending.append("escalation to Sobol' pending: `bogie gsa escalate RUNS -o study.yaml`, "
                       "plan/run/merge it, then `bogie gsa analyze RUNS --escalated RUNS2`")
    final = escalation.compose(runs.study, results, escalated)
    write_analysis(output, runs, design, final, pending, extra)
    if warn_stream == "stderr":
        warn_stream = sys.stderr
    if warn_stream is not None:
        for result in final.values():
            for text in result["warnings"]:
                print(f"bogie gsa: warning: {text}", file=warn_stream)
        for text in pending:
            print(f"bogie gsa: {text}", file=warn_stream)
    return final


def write_analysis(output: str | Path, runs: Plan, design, results: dict,
                   notes: Sequence[str] = (), attributes: dict | None = None) -> None:
    """Write a ``bogie.gsa`` file.

    Layout: attrs ``method``, ``plan_hash``, ``runs``; ``study`` (text), ``inputs`` (paths),
    ``outputs`` (labels), ``warnings``; per label ``indices/<label>`` holds the final table, its
    attrs ``method`` (``mdrm``, ``pce`` or ``sobol``: which method produced it) and
    ``validation`` (how well it was checked), and every table computed for the label is also under
    ``by_method/<method>/<label>``; attrs ``escalated_runs`` and ``escalated_plan_hash`` when an
    escalated Sobol' stage contributed; the datasets of a table are ``first_order``,
    ``total_order`` (input order) and for Sobol' ``*_confidence``, ``mean``, ``variance``,
    ``ranking``, ``warnings``; M-DRM also ``mdrm/cut_point``, ``mdrm/nodes``, ``mdrm/weights`` and
    per label the cut functions ``indices/<label>/cut_values`` (n, L), ``centre_value``,
    ``cut_mean``, ``cut_second_moment``; Morris ``mu_star``, ``mu``, ``sigma``.
    """
    all_warnings = [text for result in results.values() for text in result["warnings"]]
    all_warnings += list(notes)
    with atomic_h5(output) as h5:
        write_header(h5, GSA_FILETYPE, "warnings" if all_warnings else "ok")
        h5.attrs["method"] = runs.method
        h5.attrs["plan_hash"] = runs.hash
        h5.attrs["runs"] = runs.runs
        for key, value in (attributes or {}).items():
            h5.attrs[key] = value
        write_text(h5, "study", runs.text)
        _strings(h5, "inputs", runs.inputs_names)
        _strings(h5, "outputs", runs.labels)
        _strings(h5, "warnings", all_warnings)
        if design.mdrm_design is not None:
            group = h5.create_group("mdrm")
            write_dataset(group, "cut_point", design.mdrm_design.cut_point, "SI",
                          "cut point c, input order")
            write_dataset(group, "nodes", design.mdrm_design.nodes, "SI",
                          "Gauss nodes x_il (inputs, points)")
            write_dataset(group, "weights", design.mdrm_design.weights, "1",
                          "probability weights w_il (inputs, points)")
            write_dataset(group, "node_row", design.mdrm_design.node_row, "1",
                          "run index holding h(x_il, c_-i); 0 = the centre run reused")
        indices = h5.create_group("indices")
        descriptions = {
            "first_order": ("1", "first-order (primary) index S_i, thesis Eq. 31"),
            "total_order": ("1", "total index S_Ti, thesis Eq. 31"),
            "first_order_confidence": ("1", "bootstrap confidence half-width of S_i"),
            "total_order_confidence": ("1", "bootstrap confidence half-width of S_Ti"),
            "second_order": ("1", "second-order indices S_ij"),
            "second_order_confidence": ("1", "confidence half-width of S_ij"),
            "mean": ("SI", "mean of the output, thesis Eq. 29"),
            "variance": ("SI^2", "variance of the output, thesis Eq. 29"),
            "centre_value": ("SI", "output at the cut point h(c)"),
            "cut_values": ("SI", "cut functions h(x_il, c_-i) (inputs, points)"),
            "cut_mean": ("SI", "rho_i = E[h_i(X_i)]"),
            "cut_second_moment": ("SI^2", "theta_i = E[h_i(X_i)^2]"),
            "surrogate_r2": ("1", "share of variance at the validation runs that the M-DRM "
                             "product surrogate explains (R^2)"),
            "validation_variance": ("SI^2", "sample variance of the validation runs"),
            "mu_star": ("SI", "Morris mu* per unit probability"),
            "mu": ("SI", "Morris mu per unit probability"),
            "sigma": ("SI", "Morris sigma per unit probability"),
            "mu_star_confidence": ("SI", "bootstrap confidence half-width of mu*"),
        }
        descriptions.update({
            "pce_loo_q2": ("1", "leave-one-out Q^2 of the polynomial-chaos surrogate"),
            "pce_terms": ("1", "number of polynomial-chaos terms retained"),
            "pce_degree": ("1", "total degree of the polynomial-chaos candidate basis"),
            "pce_runs": ("1", "runs the polynomial-chaos surrogate was fitted to"),
        })

        def table(group, result) -> None:
            for key, (units, text) in descriptions.items():
                if key in result:
                    write_dataset(group, key, np.asarray(result[key], dtype=float), units, text)
            _strings(group, "ranking", result["ranking"])
            _strings(group, "warnings", result["warnings"])
            group.attrs["method"] = result.get("method", runs.method)
            group.attrs["validation"] = result.get("validation", "")

        by_method = h5.create_group("by_method")
        for label, result in results.items():
            table(indices.create_group(label), result)
            for name, other in result.get("by_method", {}).items():
                group = by_method.require_group(name)
                table(group.create_group(label), other)


# ----------------------------------------------------------------------------------------------
# all four on one machine


def run_study(study_path: str | Path, output: str | Path, jobs: int = 1,
              scheduler: str | None = None, scheduler_file: str | Path | None = None,
              work_dir: str | Path | None = None, warn_stream="stderr",
              retry_failed: bool = False) -> dict:
    """Plan, run, merge and analyze on one machine (``bogie gsa STUDY -o gsa.h5``).

    Intermediate files go to ``work_dir`` (default ``<output stem>.work`` beside the output), so
    an interrupted study resumes where it stopped when the study file is unchanged. An M-DRM
    study that escalates to Sobol' runs its second stage the same way in ``work_dir/escalated``.
    ``retry_failed`` runs the failed rows of the resumed part again (e.g. after a fix in the
    tool; the same inputs give the same result otherwise).

    Returns
    -------
    dict
        ``{label: result}`` of the analysis, plus the key ``_runs`` with the number of runs.
    """
    output = Path(output)
    work = Path(work_dir) if work_dir is not None else output.with_name(output.stem + ".work")
    work.mkdir(parents=True, exist_ok=True)
    plan_path, part_path, runs_path = work / "plan.h5", work / "part_0.h5", work / "runs.h5"
    fresh = work / "plan.new.h5"
    info = write_plan(study_path, fresh)
    if plan_path.exists() and Plan(plan_path).hash == info["plan_hash"]:
        fresh.unlink()
    else:
        shutil.move(fresh, plan_path)
        if part_path.exists():
            part_path.unlink()
    run_shard(plan_path, part_path, (0, 1), jobs=jobs, scheduler=scheduler,
              scheduler_file=scheduler_file, retry_failed=retry_failed)
    merge_parts([part_path], runs_path, plan_path)
    total = info["runs"]
    escalated_runs = None
    study_file = work / "escalated.yaml"
    if write_escalated_study_if_needed(runs_path, study_file):
        # Second stage, same machinery: its own work folder, so it resumes like the first.
        inner = run_study(study_file, work / "escalated.h5", jobs=jobs, scheduler=scheduler,
                          scheduler_file=scheduler_file, work_dir=work / "escalated",
                          warn_stream=None)
        total += inner["_runs"]
        escalated_runs = work / "escalated" / "runs.h5"
    results = analyze_runs(runs_path, output, warn_stream=warn_stream,
                           escalated_runs=escalated_runs)
    results["_runs"] = total
    return results


def write_escalated_study_if_needed(runs_path: str | Path, output: str | Path) -> bool:
    """Write the escalated Sobol' study when the M-DRM runs call for one; True if written."""
    runs = Plan(runs_path, RUNS_FILETYPE)
    method = runs.study.method
    if not isinstance(method, MdrmMethod) or "sobol" not in method.escalate:
        return False
    return bool(write_escalated_study(runs_path, output)["needed"])
