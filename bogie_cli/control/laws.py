"""On/off and clipped continuous semi-active control laws for a damper between two masses.

One compiled dispatcher, :func:`command`, maps an integer law code, a parameter row and a signal
row to a normalised damper command in [0, 1] (0 = off, 1 = on; the damper model turns it into a
current/voltage and a force, see :mod:`bogie_cli.control.dampers`).

Notation and signs (REFERENCES 5.3)
-----------------------------------
Upper mass s (bogie frame for a primary damper, thesis cart 2), lower mass u (axle box /
wheelset, cart 1). Absolute displacements x_s, x_u [m], velocities v_s, v_u [m/s] and
accelerations a_s, a_u [m/s^2] along the damper direction, all positive in the same direction;
x_rel = x_s - x_u and v_rel = v_s - v_u are the damper extension and its rate (measured at the
damper points, so they are separate signals). The damper force F = c v_rel is positive in
tension; it acts by -F on the upper mass. An ideal skyhook damper c_sky would apply
-c_sky v_s to the upper mass; the semi-active damper can only reproduce it when v_s v_rel >= 0.

Laws (code: "on" condition; source)
-----------------------------------
0  ``PASSIVE_OFF``: never on (baseline).
1  ``PASSIVE_ON``: always on (baseline).
2  ``SKYHOOK``: v_s v_rel >= 0. Thesis Eq. (28) (x_2 = frame, x_1 = axle box); Karnopp,
   Crosby & Harwood, J. Eng. Ind. 96:619 (1974).
3  ``GROUNDHOOK``: -v_u v_rel >= 0. Valasek et al., Vehicle Syst. Dyn. 27:289 (1997). This is
   also Eq. (28) with the two masses swapped.
4  ``HYBRID``: alpha sigma_sky + (1 - alpha) sigma_gnd >= 0 with sigma_sky = v_s v_rel and
   sigma_gnd = -v_u v_rel; alpha = ``P_RATIO`` (1 gives law 2, 0 gives law 3). Goncalves &
   Ahmadian, Shock Vib. 10:59 (2003). REFERENCES 5.3 writes each sigma "if >= 0"; clipped that
   way the sum is never negative (sigma_sky + sigma_gnd = v_rel^2), so the law would always be
   on: the clipping belongs to the continuous form (law 15) only.
5  ``DISPLACEMENT_SKYHOOK``: x_s v_rel >= 0. Koo, Ahmadian et al. (2004).
6  ``DISPLACEMENT_GROUNDHOOK``: -x_u v_rel >= 0. Koo, Ahmadian, Setareh & Murray, J. Vib.
   Control (2004); also law 5 with the masses swapped.
7  ``RELATIVE_DV``: x_rel v_rel < 0, i.e. the damper force opposes the spring force -k x_rel
   on the upper mass (Rakheja & Sankar 1985).
8  ``VELOCITY_THRESHOLD``: |v_rel| >= ``P_THRESHOLD`` [m/s].
9  ``ACCELERATION``: a_s v_rel >= 0 (acceleration-driven damper, Savaresi et al. 2005).
10 ``ACCELERATION_SWAPPED``: -a_u v_rel >= 0 (law 9 with the masses swapped).
11 ``MIXED_SH_ADD``: skyhook where a_s^2 - w_c^2 v_s^2 <= 0, ADD elsewhere; w_c =
   ``P_RATIO`` [rad/s] (Savaresi & Spelta, J. Dyn. Syst. Meas. Control 129:382, 2007).
12 ``POWER_DRIVEN``: c = -k x_rel / v_rel clipped to [c_min, c_max], k = ``P_STIFFNESS``
   (power-driven damper, Morselli & Zanasi, Mechatronics 18:364, 2008; the clipped continuous
   form of law 7).
13 ``SKYHOOK_CONTINUOUS``: c = c_sky v_s / v_rel where v_s v_rel >= 0 (clipped), c_min
   elsewhere; c_sky = ``P_GAIN`` [N s/m].
14 ``GROUNDHOOK_CONTINUOUS``: c = -c_gnd v_u / v_rel where -v_u v_rel >= 0 (clipped).
15 ``HYBRID_CONTINUOUS``: F = G [alpha sigma_sky + (1 - alpha) sigma_gnd] with sigma_sky =
   v_s (where v_s v_rel >= 0) and sigma_gnd = -v_u (where -v_u v_rel >= 0), c = F / v_rel
   clipped; G = ``P_GAIN`` [N s/m] (Goncalves & Ahmadian 2003).
16 ``DISPLACEMENT_SKYHOOK_CONTINUOUS``: c = k_sky x_s / v_rel where x_s v_rel >= 0 (clipped),
   k_sky = ``P_GAIN`` [N/m].
17 ``DISPLACEMENT_GROUNDHOOK_CONTINUOUS``: c = -k_gnd x_u / v_rel where -x_u v_rel >= 0.

The continuous laws turn the wanted damping c into a command (c - c_min) / (c_max - c_min),
which is exact for the two-state and Bingham viscous models and a linear approximation for the
Bouc-Wen model; c_min and c_max (``P_C_MIN``, ``P_C_MAX``) are the damper's equivalent off/on
damping. The sign conventions follow REFERENCES 5.3, which marks them unconfirmed against each
paper; the on/off conditions all reduce to "on when the wanted force has the sign of v_rel",
which is what keeps every law passive.
"""

from __future__ import annotations

import numpy as np
from numba import njit

(PASSIVE_OFF, PASSIVE_ON, SKYHOOK, GROUNDHOOK, HYBRID, DISPLACEMENT_SKYHOOK,
 DISPLACEMENT_GROUNDHOOK, RELATIVE_DV, VELOCITY_THRESHOLD, ACCELERATION,
 ACCELERATION_SWAPPED, MIXED_SH_ADD, POWER_DRIVEN, SKYHOOK_CONTINUOUS, GROUNDHOOK_CONTINUOUS,
 HYBRID_CONTINUOUS, DISPLACEMENT_SKYHOOK_CONTINUOUS,
 DISPLACEMENT_GROUNDHOOK_CONTINUOUS) = range(18)
N_LAWS = 18
LAW_NAMES = (
    "passive_off", "passive_on", "skyhook", "groundhook", "hybrid", "displacement_skyhook",
    "displacement_groundhook", "relative_dv", "velocity_threshold", "acceleration",
    "acceleration_swapped", "mixed_sh_add", "power_driven", "skyhook_continuous",
    "groundhook_continuous", "hybrid_continuous", "displacement_skyhook_continuous",
    "displacement_groundhook_continuous",
)
ON_OFF_LAWS = tuple(range(12))
CONTINUOUS_LAWS = tuple(range(12, 18))

# Parameter columns of a law row.
P_C_MIN, P_C_MAX = 0, 1  # equivalent off/on damping of the damper [N s/m]
P_GAIN = 2  # c_sky, c_gnd, G [N s/m] or k_sky, k_gnd [N/m]
P_RATIO = 3  # hybrid weight alpha [1] or mixed SH-ADD crossover w_c [rad/s]
P_THRESHOLD = 4  # relative-velocity threshold [m/s]
P_STIFFNESS = 5  # suspension stiffness of the power-driven law [N/m]
P_DEADBAND = 6  # |v_rel| below which the continuous laws give c_min [m/s]
N_LAW_PARAMS = 8

# Signal columns of a signal row.
S_XS, S_VS, S_AS, S_XU, S_VU, S_AU, S_XREL, S_VREL = range(8)
N_SIGNALS = 8


#: The signals each law reads (its sensor rows; a signal without a row reads zero). The
#: engine samples only these: sensing all eight for every law made the state vector of model A
#: with eight dampers six times its DOF count and the per-step sensor work four times the
#: needed (tests/unit/test_control_signals.py checks that no other signal moves a command).
LAW_SIGNALS = (
    (), (),  # passive_off, passive_on
    (S_VS, S_VREL), (S_VU, S_VREL), (S_VS, S_VU, S_VREL),  # skyhook, groundhook, hybrid
    (S_XS, S_VREL), (S_XU, S_VREL),  # displacement skyhook, groundhook
    (S_XREL, S_VREL), (S_VREL,),  # relative_dv, velocity_threshold
    (S_AS, S_VREL), (S_AU, S_VREL), (S_VS, S_AS, S_VREL),  # acceleration(_swapped), mixed
    (S_XREL, S_VREL),  # power_driven
    (S_VS, S_VREL), (S_VU, S_VREL), (S_VS, S_VU, S_VREL),  # skyhook, groundhook, hybrid (cont.)
    (S_XS, S_VREL), (S_XU, S_VREL),  # displacement skyhook, groundhook (continuous)
)


def law_code(name: str) -> int:
    """Integer code of a law from its name in :data:`LAW_NAMES` (KeyError if unknown)."""
    return {n: i for i, n in enumerate(LAW_NAMES)}[name]


def law_parameters(c_min: float, c_max: float, gain: float = 0.0, ratio: float = 0.5,
                   threshold: float = 0.0, stiffness: float = 0.0,
                   deadband: float = 1e-6) -> np.ndarray:
    """Parameter row of a law.

    Parameters
    ----------
    c_min, c_max : float
        Equivalent damping of the damper off and on [N s/m].
    gain : float
        Gain of the continuous laws: c_sky, c_gnd, G [N s/m] or k_sky, k_gnd [N/m].
    ratio : float
        Hybrid weight alpha [1], or the crossover frequency of the mixed SH-ADD law [rad/s].
    threshold : float
        Relative-velocity threshold [m/s].
    stiffness : float
        Suspension stiffness k of the power-driven law [N/m].
    deadband : float
        |v_rel| below which a continuous law gives c_min (avoids dividing by zero) [m/s].
    """
    p = np.zeros(N_LAW_PARAMS)
    p[P_C_MIN], p[P_C_MAX], p[P_GAIN], p[P_RATIO] = c_min, c_max, gain, ratio
    p[P_THRESHOLD], p[P_STIFFNESS], p[P_DEADBAND] = threshold, stiffness, deadband
    return p


# (the engine calls these in its time loop: no reference counting, see control.dampers)
@njit(cache=True, _nrt=False)
def _on(flag):
    return 1.0 if flag else 0.0


@njit(cache=True, _nrt=False)
def _clipped(p, wanted_force, v_rel):
    # wanted damping c = F / v_rel, clipped to the damper's range, as a command in [0, 1]
    if abs(v_rel) < p[P_DEADBAND] or wanted_force * v_rel <= 0.0:
        return 0.0
    span = p[P_C_MAX] - p[P_C_MIN]
    if span <= 0.0:
        return 0.0
    cmd = (wanted_force / v_rel - p[P_C_MIN]) / span
    if cmd < 0.0:
        return 0.0
    if cmd > 1.0:
        return 1.0
    return cmd


@njit(cache=True, _nrt=False)
def command(law, params, signals):
    """Damper command of one law.

    Parameters
    ----------
    law : int
        Law code (module docstring).
    params : numpy.ndarray
        Law parameter row (``P_*`` columns).
    signals : numpy.ndarray
        Measured signals (``S_*`` columns) [m, m/s, m/s^2].

    Returns
    -------
    float
        Normalised command in [0, 1] [1].
    """
    xs, vs, a_s = signals[S_XS], signals[S_VS], signals[S_AS]
    xu, vu, au = signals[S_XU], signals[S_VU], signals[S_AU]
    xr, vr = signals[S_XREL], signals[S_VREL]
    if law == PASSIVE_OFF:
        return 0.0
    if law == PASSIVE_ON:
        return 1.0
    if law == SKYHOOK:
        return _on(vs * vr >= 0.0)
    if law == GROUNDHOOK:
        return _on(-vu * vr >= 0.0)
    if law == HYBRID:
        alpha = params[P_RATIO]
        return _on(alpha * vs * vr - (1.0 - alpha) * vu * vr >= 0.0)
    if law == DISPLACEMENT_SKYHOOK:
        return _on(xs * vr >= 0.0)
    if law == DISPLACEMENT_GROUNDHOOK:
        return _on(-xu * vr >= 0.0)
    if law == RELATIVE_DV:
        return _on(xr * vr < 0.0)
    if law == VELOCITY_THRESHOLD:
        return _on(abs(vr) >= params[P_THRESHOLD])
    if law == ACCELERATION:
        return _on(a_s * vr >= 0.0)
    if law == ACCELERATION_SWAPPED:
        return _on(-au * vr >= 0.0)
    if law == MIXED_SH_ADD:
        wc = params[P_RATIO]
        if a_s * a_s - wc * wc * vs * vs <= 0.0:
            return _on(vs * vr >= 0.0)
        return _on(a_s * vr >= 0.0)
    if law == POWER_DRIVEN:
        return _clipped(params, -params[P_STIFFNESS] * xr, vr)
    if law == SKYHOOK_CONTINUOUS:
        return _clipped(params, params[P_GAIN] * vs, vr)
    if law == GROUNDHOOK_CONTINUOUS:
        return _clipped(params, -params[P_GAIN] * vu, vr)
    if law == HYBRID_CONTINUOUS:
        alpha = params[P_RATIO]
        sky = vs if vs * vr >= 0.0 else 0.0
        gnd = -vu if -vu * vr >= 0.0 else 0.0
        return _clipped(params, params[P_GAIN] * (alpha * sky + (1.0 - alpha) * gnd), vr)
    if law == DISPLACEMENT_SKYHOOK_CONTINUOUS:
        return _clipped(params, params[P_GAIN] * xs, vr)
    if law == DISPLACEMENT_GROUNDHOOK_CONTINUOUS:
        return _clipped(params, -params[P_GAIN] * xu, vr)
    return 0.0
