"""The engine samples only the signals a control law reads (``laws.LAW_SIGNALS``).

Reference: the laws themselves (``laws.command``, REFERENCES 5.3): a signal outside a law's list
must not move its command, so leaving its sensor out cannot change a run; exact equality, since
the same arithmetic runs on the same read signals. The sensors that remain keep the noise
channel they had when all eight signals were sampled, so their seeded draws are unchanged.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from bogie_cli.control import laws as L
from bogie_cli.control.sensors import SN_CHANNEL

REPO = Path(__file__).resolve().parents[2]
ROW = L.law_parameters(1000.0, 5000.0, gain=3000.0, ratio=0.7, threshold=0.02,
                       stiffness=1.2e6)
SCALE = np.array([1e-3, 0.05, 2.0, 1e-3, 0.05, 5.0, 1e-3, 0.05])


def test_every_law_has_a_signal_list():
    assert len(L.LAW_SIGNALS) == L.N_LAWS
    for used in L.LAW_SIGNALS:
        assert set(used) <= set(range(L.N_SIGNALS))


@pytest.mark.parametrize("law", range(L.N_LAWS), ids=L.LAW_NAMES)
def test_signals_outside_the_list_do_not_move_the_command(law):
    rng = np.random.default_rng(law)
    used = list(L.LAW_SIGNALS[law])
    unused = [s for s in range(L.N_SIGNALS) if s not in used]
    moved = set()
    for _ in range(400):
        s = rng.normal(size=L.N_SIGNALS) * SCALE
        base = L.command(law, ROW, s)
        t = s.copy()
        t[unused] = rng.normal(size=len(unused)) * SCALE[unused] * 10.0
        assert L.command(law, ROW, t) == base
        # and the listed ones are read: changing one alone moves the command somewhere
        for k in used:
            t = s.copy()
            t[k] = -s[k] * 3.0 + rng.normal() * SCALE[k]
            if L.command(law, ROW, t) != base:
                moved.add(k)
    assert moved == set(used)


def _skyhook_model(tmp_path, **semi_active):
    """Model A with MR dampers in z under skyhook (extra ``semi_active`` entries)."""
    from bogie_cli.config.scenario import load_scenario
    from bogie_cli.simulation import build_model

    vehicle = yaml.safe_load((REPO / "scenarios/vehicles/manchester_passenger.yaml").read_text())
    vehicle = vehicle["vehicle"]
    vehicle["semi_active"] = [{"directions": ["z"], "law": "skyhook",
                               "damper_model": "bouc_wen", **semi_active}]
    path = tmp_path / "mr.yaml"
    path.write_text(yaml.safe_dump({
        "name": "mr", "vehicle": vehicle, "speed": 55.556, "distance": 60.0, "seed": 1,
        "track": str(REPO / "scenarios/tracks/tangent_erri_low.yaml"),
        "solver": {"time_step": 1.0e-3}, "post": {"settle_distance": 10.0}}))
    model, _ = build_model(load_scenario(path))
    return model


def test_skyhook_dampers_sample_two_signals_on_their_old_noise_channels(tmp_path):
    model = _skyhook_model(tmp_path, sensor={"velocity_noise": 1e-3})
    rows = model.topology.sensor_rows
    controllers = model.topology.controllers
    assert len(controllers) == 8 and len(rows) == 2 * len(controllers)
    for (ints, sensor) in rows:
        c, signal = ints[0], ints[1]
        assert signal in (L.S_VS, L.S_VREL)
        # channel = position among all eight signals of all controllers, as before
        assert sensor[SN_CHANNEL] == L.N_SIGNALS * c + signal


def test_batch_integration_refuses_controlled_elements(tmp_path):
    # The batch integrator has no per-step controller update, so a batch of semi-active designs
    # would run with frozen dampers: it is refused, naming the field.
    from bogie_cli.engine.simulate import run_batch
    from bogie_cli.errors import InputError

    model = _skyhook_model(tmp_path)
    with pytest.raises(InputError, match="controlled") as error:
        run_batch([model, model], 55.556, 0.1)
    assert error.value.field == "vehicle.semi_active"
