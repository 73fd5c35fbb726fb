"""The on-disk cache of the automatic time step (io.step_cache): a cached step is bitwise the
step the rule computes, a damaged entry is recomputed, and the key follows the inputs.

The reference is the uncached computation itself (``engine.step_size.automatic_time_step`` on
the same assembled model): the cache must return exactly that float, so every comparison is
``==`` with no tolerance.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from bogie_cli.engine.stability import linear_model
from bogie_cli.engine.step_size import automatic_time_step
from bogie_cli.io import step_cache
from bogie_cli.io.step_cache import cached_step, step_key

REPO = Path(__file__).resolve().parents[2]
SPEED, RATE, WAVELENGTH = 55.556, 200.0, 3.0


@pytest.fixture(scope="module")
def model():
    from bogie_cli.simulation import build_model, load_scenario

    loaded = load_scenario(REPO / "scenarios" / "default.yaml", {"distance": 50.0}, None)
    return build_model(loaded)[0]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("BOGIE_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache" / "step"


def _computed(model, speed=SPEED):
    return automatic_time_step(model, speed, RATE, WAVELENGTH)


def test_cached_step_is_the_computed_step_and_is_read_back_without_computing(model, folder):
    reference = _computed(model)
    first = cached_step(model, SPEED, RATE, WAVELENGTH, lambda: _computed(model))
    assert first == reference
    assert len(list(folder.glob("step-*.txt"))) == 1

    def refuse():
        raise AssertionError("the step was computed although it is cached")

    assert cached_step(model, SPEED, RATE, WAVELENGTH, refuse) == reference


def test_a_damaged_entry_is_recomputed(model, folder):
    reference = _computed(model)
    cached_step(model, SPEED, RATE, WAVELENGTH, lambda: reference)
    (entry,) = folder.glob("step-*.txt")
    for damaged in ("", entry.name[5:-4] + "\nnot a number\n", "another key\n0x1p-8\n",
                    entry.name[5:-4] + "\n-0x1p-8\n"):
        entry.write_text(damaged, encoding="ascii")
        calls: list[int] = []
        value = cached_step(model, SPEED, RATE, WAVELENGTH,
                            lambda calls=calls: calls.append(1) or reference)
        assert value == reference and calls == [1], damaged


def test_key_follows_speed_rate_wavelength_and_the_vehicle_but_not_the_track(model):
    linear = linear_model(model).kernel_model()
    base = step_key(linear, SPEED, RATE, WAVELENGTH)
    assert step_key(linear, SPEED, RATE, WAVELENGTH) == base
    assert step_key(linear, SPEED * (1 + 1e-15), RATE, WAVELENGTH) != base
    assert step_key(linear, SPEED, 2 * RATE, WAVELENGTH) != base
    assert step_key(linear, SPEED, RATE, 2 * WAVELENGTH) != base
    stiffer = model.arrays["elf"].copy()
    stiffer[0, 6] *= 1.01
    assert step_key(linear_model(model.with_arrays(elf=stiffer)).kernel_model(), SPEED, RATE,
                    WAVELENGTH) != base
    # The step rule linearises on tangent track: another track gives the same key.
    on_other_track = model.with_track(model.trk * 2.0, model.track_start, model.track_step)
    assert step_key(linear_model(on_other_track).kernel_model(), SPEED, RATE,
                    WAVELENGTH) == base


def test_switched_off_cache_always_computes(model, monkeypatch, tmp_path):
    monkeypatch.setenv("BOGIE_CACHE_DIR", "off")
    assert step_cache.step_cache_directory() is None
    calls = []
    for _ in range(2):
        cached_step(model, SPEED, RATE, WAVELENGTH, lambda: calls.append(1) or 1e-3)
    assert calls == [1, 1]
