"""Speed of the post-processors on a run-sized record.

Record: 300 s at 200 Hz (60 000 samples) of random floor accelerations at 3 points and random
wheel forces on 4 wheelsets at 50 m/s (15 km of track). Prints the wall time of
``comfort_metrics`` (default FFT weighting) against the same call with the bilinear IIR
weighting, of ``safety_metrics`` and of ``wear_metrics``, and, as the baseline measured in the
same run, the EN 14363 2 m sliding mean done vectorised (running integral) against a direct
per-window numpy mean (one window at a time, the obvious implementation).
Run: ``NUMBA_CACHE_DIR=.numba_cache .venv/bin/python bench/post_speed.py``.
"""

from __future__ import annotations

import time

import numpy as np

from bogie_cli.post import comfort_metrics, safety_metrics, wear_metrics
from bogie_cli.post.common import sliding_mean


def best_of(fn, repeat=3):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def direct_sliding_mean(s, x, window, step):
    centres = s[0] + window / 2 + step * np.arange(int((s[-1] - s[0] - window) / step) + 1)
    out = np.empty((centres.size,) + x.shape[1:])
    for i, c in enumerate(centres):
        inside = (s >= c - window / 2) & (s <= c + window / 2)
        out[i] = x[inside].mean(axis=0)
    return centres, out


def main():
    rng = np.random.default_rng(0)
    fs, duration, speed = 200.0, 300.0, 50.0
    n = int(fs * duration)
    t = np.arange(n) / fs
    s = speed * t
    acc = rng.standard_normal((n, 3, 3)) * 0.3
    y = rng.standard_normal((n, 4, 2)) * 5e3
    q = 70e3 + rng.standard_normal((n, 4, 2)) * 5e3
    shape = (n, 4, 2)
    wear_args = [rng.standard_normal(shape) * 1e3 for _ in range(3)]
    wear_args += [rng.standard_normal(shape) * 1e-3 for _ in range(3)]
    wear_args += [np.full(shape, 70e3)]

    t_fft, _ = best_of(lambda: comfort_metrics(acc, fs))
    t_iir, _ = best_of(lambda: comfort_metrics(acc, fs, filter_method="iir"))
    t_safe, _ = best_of(lambda: safety_metrics(s, y, q, 140e3, fs, hunting_frequency=5.0))
    t_wear, _ = best_of(lambda: wear_metrics(t, speed, *wear_args))
    sum_y = y.sum(axis=2)
    t_vec, (_, m_vec) = best_of(lambda: sliding_mean(s, sum_y, 2.0, 0.5))
    t_dir, (_, m_dir) = best_of(lambda: direct_sliding_mean(s, sum_y, 2.0, 0.5), repeat=1)
    print(f"record: {duration:.0f} s at {fs:.0f} Hz, 3 floor points, 4 wheelsets")
    print(f"comfort_metrics (fft weighting): {t_fft * 1e3:8.1f} ms  "
          f"({duration / t_fft:,.0f} record-s per wall-s)")
    print(f"comfort_metrics (iir weighting): {t_iir * 1e3:8.1f} ms  ratio fft/iir "
          f"{t_fft / t_iir:.2f}")
    print(f"safety_metrics:                  {t_safe * 1e3:8.1f} ms  "
          f"({duration / t_safe:,.0f} record-s per wall-s)")
    print(f"wear_metrics:                    {t_wear * 1e3:8.1f} ms")
    print(f"2 m sliding mean, running integral {t_vec * 1e3:.2f} ms vs per-window loop "
          f"{t_dir * 1e3:.1f} ms: speed-up {t_dir / t_vec:.0f}x "
          f"(max difference {np.max(np.abs(m_vec - m_dir)):.3g} N on white noise: trapezoidal vs "
          "equal sample weights at the window ends)")


if __name__ == "__main__":
    main()
