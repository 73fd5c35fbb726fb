"""Speed of irregularity synthesis: FFT random-phase synthesis vs a direct harmonic sum.

Prints the time to build complete TrackTables (curve track, ERRI B176 low, four channels) and,
on a shorter stretch, the FFT synthesis of one channel against the direct sum
``sum_k a_k cos(2 pi f_k s + phi_k)`` of the same harmonics and phases (the textbook method,
vectorised with numpy in chunks), measured in the same run, with the maximum difference between
the two as a correctness check. Run: ``.venv/bin/python bench/track_synthesis.py``.
"""

from __future__ import annotations

import time

import numpy as np

from bogie_cli.track.alignment import curve, tangent, transition
from bogie_cli.track.build import PsdIrregularitySpec, build_tables
from bogie_cli.track.irregularities import (
    DEFAULT_PERIOD,
    harmonic_amplitudes,
    spectrum_psd,
    synthesise_channel,
)


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def direct_sum(index, amplitude, phase, s, period, chunk=256):
    x = np.zeros_like(s)
    for k0 in range(0, index.size, chunk):  # chunks over harmonics, vectorised over s
        f = index[k0:k0 + chunk, None] / period
        x += (amplitude[k0:k0 + chunk, None]
              * np.cos(2 * np.pi * f * s[None, :] + phase[k0:k0 + chunk, None])).sum(axis=0)
    return x


def main():
    sections = [tangent(500.0), transition(150.0), curve(1200.0, 2000.0, 0.15),
                transition(150.0), tangent(7200.0)]
    spec = PsdIrregularitySpec("erri_b176", "low")
    t_tables, tables = best_of(lambda: build_tables(sections, 10_000.0, 0.1, seed=1,
                                                    irregularities=spec))
    print(f"build_tables, 10 km at 0.1 m ({tables.size} samples, 4 channels): "
          f"{t_tables * 1e3:.1f} ms")

    psd = spectrum_psd("erri_b176", "low", "vertical_level")
    s = np.arange(0.0, 2000.0, 0.1)
    index, amplitude = harmonic_amplitudes(psd, 3.0, 150.0, DEFAULT_PERIOD)
    phase = np.random.default_rng(5).uniform(0.0, 2.0 * np.pi, size=index.size)
    t_fft, x_fft = best_of(lambda: synthesise_channel(psd, s, np.random.default_rng(5)))
    t_dir, x_dir = best_of(lambda: direct_sum(index, amplitude, phase, s, DEFAULT_PERIOD),
                           repeat=1)
    err = np.max(np.abs(x_fft - x_dir)) / np.std(x_dir)
    print(f"one channel, 2 km at 0.1 m, {index.size} harmonics: FFT {t_fft * 1e3:.1f} ms, "
          f"direct sum {t_dir * 1e3:.1f} ms, speed-up x{t_dir / t_fft:.0f}, "
          f"max difference {err:.2e} rms")


if __name__ == "__main__":
    main()
