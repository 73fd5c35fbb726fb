"""The in-loop wear number of models B/C counts both patches of a two-point contact (issue 9).

Model B in the R = 150 m curve (the shipped ``curve_r150_model_b`` scenario): its wheels run in
two-point contact, so the second (flange or second tread) Hertz patch carries load with its own
creepages and creep forces. Thesis Eq. 14-16 sum the energy dissipated in every contact patch
of a wheel, as the ECF-A post-processor does (``wear_postprocessor.wear_metrics_from_arrays``
sums its contacts per wheel before the rms): the run's ``wear.*`` metrics must equal that sum
computed from the stored result file (main patch datasets plus ``second_patch_*``).
"""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.config.scenario import load_scenario
from tests.cli.conftest import SCENARIOS

MAIN = ("creep_force_longitudinal", "creep_force_lateral", "spin_moment",
        "creepage_longitudinal", "creepage_lateral", "creepage_spin", "normal_force")


def _tgamma(p):
    return (np.abs(p["creep_force_longitudinal"] * p["creepage_longitudinal"])
            + np.abs(p["creep_force_lateral"] * p["creepage_lateral"])
            + np.abs(p["spin_moment"] * p["creepage_spin"]))


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    from bogie_cli.results import SimulationResult
    from bogie_cli.simulation import run_scenario, write_result

    loaded = load_scenario(SCENARIOS / "curve_r150_model_b.yaml")
    outcome = run_scenario(loaded)
    assert outcome.status == "ok", outcome.reason
    path = tmp_path_factory.mktemp("wear") / "run.h5"
    write_result(path, loaded, outcome)
    import h5py

    with h5py.File(path, "r") as h5:
        result = SimulationResult(h5, path)
        main = {name: result.per_wheel(name) for name in MAIN}
        second = {name: result.per_wheel(f"second_patch_{name}") for name in MAIN}
        distance = h5["distance"][()] if "distance" in h5 else None
    time = outcome.output.time
    distance = outcome.output.distance if distance is None else distance
    keep = distance >= distance[0] + loaded.config.post.settle_distance
    return (outcome, main, second, time, keep, float(outcome.output.speed),
            loaded.config.post.wear, path)


def test_second_patch_carries_load_in_the_curve(stored):
    _, _, second, _, keep, _, _, _ = stored
    # Not round-off: a second patch of a few hundred newtons, sliding on its own creepage.
    assert second["normal_force"][keep].max() > 300.0
    assert np.abs(second["creepage_longitudinal"][keep]).max() > 1e-3


def test_in_loop_wear_is_the_sum_over_both_patches_of_the_stored_outputs(stored):
    # Reference: thesis Eq. 14 per patch, summed per wheel, then Eq. 16 (rms over time by the
    # trapezoidal rule over the kept samples), the dissipated energy (integral of V T gamma)
    # and Archard (Eq. 13) per patch with ds = V |(nu_xi, nu_eta)| dt; recomputed here from
    # the stored datasets with numpy. Tolerance 1e-12: the same sums in another order.
    outcome, main, second, time, keep, speed, wear, _ = stored
    t = time[keep]
    e = _tgamma({k: v[keep] for k, v in main.items()}) + _tgamma(
        {k: v[keep] for k, v in second.items()})
    dt = np.diff(t)[:, None, None]

    def integral(values):
        return np.sum(0.5 * (values[1:] + values[:-1]) * dt, axis=0)

    per_wheel = np.sqrt(integral(e**2) / (t[-1] - t[0]))
    metrics = outcome.metrics
    assert metrics["wear.energy_rms"].value == pytest.approx(per_wheel.max(), rel=1e-12)
    total = e.sum(axis=(1, 2))
    assert metrics["wear.energy_rms_total"].value == pytest.approx(
        np.sqrt(np.sum(0.5 * (total[1:] ** 2 + total[:-1] ** 2) * dt[:, 0, 0])
                / (t[-1] - t[0])), rel=1e-12)
    assert metrics["wear.dissipated_energy"].value == pytest.approx(
        float(np.sum(integral(speed * e))), rel=1e-12)
    volume = 0.0
    for patch in (main, second):
        p = {k: v[keep] for k, v in patch.items()}
        rate = speed * np.hypot(p["creepage_longitudinal"], p["creepage_lateral"])
        volume += float(np.sum(integral(wear.wear_coefficient * np.maximum(
            p["normal_force"], 0.0) * rate))) / wear.hardness
    assert metrics["wear.archard_volume"].value == pytest.approx(volume, rel=1e-12)
    # The second patch's share is far above the tolerance, so the equalities above fail if
    # it is left out: 5.8e-5 of the dissipated energy in this curve (its patches carry up to
    # 0.8 kN; the flange contact itself is mostly the main patch's, on the table's flange
    # branch).
    main_only = _tgamma({k: v[keep] for k, v in main.items()}).sum(axis=(1, 2))
    assert np.sum(integral(speed * e)) > (1.0 + 2e-5) * float(
        np.sum(0.5 * (main_only[1:] + main_only[:-1]) * dt[:, 0, 0]) * speed)


def test_post_processing_the_file_gives_the_run_s_wear_metrics(stored):
    # `bogie post` recomputes the metrics from the stored file: with the second patch's
    # datasets read back it gives the run's wear metrics (same arrays, same arithmetic).
    from bogie_cli.simulation import postprocess_file

    outcome, *_, path = stored
    values = postprocess_file(path)["metrics"]
    for name in ("energy_rms", "energy_rms_total", "dissipated_energy", "archard_volume"):
        assert values[f"wear.{name}"] == pytest.approx(outcome.metrics[f"wear.{name}"].value,
                                                       rel=1e-12)
