"""Wear indices (thesis Eq. 13, 14, 16) on hand-computable creep histories."""

from __future__ import annotations

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.post.wear import archard_volume, energy_rms, wear_metrics, wear_number


def _constant(n, value):
    return np.full((n, 2, 2), value, dtype=float)


def _inputs(t):
    n = t.size
    fx, fy, m = _constant(n, 2000.0), _constant(n, -3000.0), _constant(n, 10.0)
    nu_x, nu_y, phi = _constant(n, 0.002), _constant(n, 0.001), _constant(n, 0.05)
    normal = _constant(n, 80e3)
    # Wheel (1, right) works twice as hard: creepages doubled.
    for arr in (nu_x, nu_y, phi):
        arr[:, 1, 1] *= 2.0
    return fx, fy, m, nu_x, nu_y, phi, normal


def test_constant_creep_gives_hand_values():
    rng = np.random.default_rng(13)
    t = np.sort(rng.uniform(0.0, 10.0, 500))  # non-uniform steps: trapezoid exact for constants
    t[0], t[-1] = 0.0, 10.0
    speed = 30.0
    fx, fy, m, nu_x, nu_y, phi, normal = _inputs(t)
    metrics = wear_metrics(t, speed, fx, fy, m, nu_x, nu_y, phi, normal,
                           wear_coefficient=1e-4, hardness=2.6e9)
    # Thesis Eq. 14/16 by hand: |2000*0.002| + |-3000*0.001| + |10*0.05| = 4 + 3 + 0.5 = 7.5 N,
    # doubled (15 N) on wheelset 1 right; rms of a constant is the constant. Round-off 1e-12.
    assert metrics["energy_rms"].value == pytest.approx(15.0, rel=1e-12)
    assert metrics["energy_rms"].per_point["wheelset0_left"] == pytest.approx(7.5, rel=1e-12)
    assert metrics["energy_rms"].units == "N"
    # Sum over the 4 wheels: 3 * 7.5 + 15 = 37.5 N.
    assert metrics["energy_rms_total"].value == pytest.approx(37.5, rel=1e-12)
    # Dissipated energy: V * T gamma * duration = 30 * 37.5 * 10 = 11250 J.
    assert metrics["dissipated_energy"].value == pytest.approx(11250.0, rel=1e-12)
    assert metrics["dissipated_energy"].units == "J"
    # Archard, thesis Eq. 13: s = |(0.002, 0.001)| * 30 m/s * 10 s = 0.6708 m per normal wheel,
    # doubled on wheel (1, right); V = k N s / H = 1e-4 * 80e3 * s / 2.6e9.
    s_wheel = np.hypot(0.002, 0.001) * 30.0 * 10.0
    v_wheel = 1e-4 * 80e3 * s_wheel / 2.6e9
    assert metrics["archard_volume"].per_point["wheelset0_right"] == pytest.approx(v_wheel,
                                                                                  rel=1e-12)
    assert metrics["archard_volume"].value == pytest.approx(5.0 * v_wheel, rel=1e-12)
    assert metrics["archard_volume"].units == "m^3"


def test_signed_equation_14():
    # Eq. 14 as written keeps signs: 4 - 3 + 0.5 = 1.5 N (hand value, exact).
    e = wear_number(2000.0, -3000.0, 10.0, 0.002, 0.001, 0.05, signed=True)
    assert float(e) == pytest.approx(1.5, rel=1e-12)


def test_rms_of_sinusoidal_wear_number():
    # T gamma = F nu0 |sin(w t)| over whole periods: rms = F nu0 / sqrt(2) (analytic).
    # 1e-5: trapezoidal rule with 2000 samples per period.
    t = np.linspace(0.0, 2.0, 4001)
    e = 500.0 * np.abs(np.sin(2 * np.pi * 1.0 * t))
    assert float(energy_rms(t, e)) == pytest.approx(500.0 / np.sqrt(2.0), rel=1e-5)


def test_archard_with_speed_history_and_contact_loss():
    t = np.linspace(0.0, 4.0, 401)
    speed = 10.0 + 5.0 * t  # sliding distance = nu * (10 t + 2.5 t^2) = nu * 80 m at t = 4 s
    normal = _constant(t.size, 50e3)
    normal[:, 0, 0] = -1.0  # contact lost on one wheel: no wear
    nu = _constant(t.size, 0.001)
    volume = archard_volume(t, speed, normal, nu, np.zeros_like(nu), 2e-4, 2e9)
    # Hand value: 2e-4 * 50e3 * 0.08 m / 2e9 (trapezoid exact for a linear integrand).
    np.testing.assert_allclose(volume, [[0.0, 4e-10], [4e-10, 4e-10]], rtol=1e-12)


def test_wear_input_errors():
    t = np.linspace(0.0, 1.0, 11)
    args = list(_inputs(t))
    with pytest.raises(InputError, match="time"):
        wear_metrics(t[::-1].copy(), 30.0, *args)
    args_bad = list(args)
    args_bad[3] = args_bad[3][:, :1]
    with pytest.raises(InputError, match="shape"):
        wear_metrics(t, 30.0, *args_bad)
    with pytest.raises(InputError, match="hardness"):
        wear_metrics(t, 30.0, *args, hardness=-1.0)
    with pytest.raises(InputError, match="speed"):
        wear_metrics(t, -3.0, *args)
