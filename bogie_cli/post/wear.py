"""Wheel-rail wear indices (thesis section 3.3, Eq. 13, 14 and 16).

Every array has shape (n_samples, n_wheelsets, 2), side 0 = left, 1 = right, sampled at the
instants ``time``. Units:

* creep forces F_xi, F_eta [N], spin moment M [N m];
* creepages nu_xi, nu_eta [1] (slip velocity over the reference speed V, thesis Eq. 15) and spin
  phi [1/m];
* so the wear number T gamma = |F_xi nu_xi| + |F_eta nu_eta| + |M phi| is a dissipated energy per
  unit distance travelled, [N] = [J/m]. Multiplied by V it is a power [W].

Metrics (the study objective is ``energy_rms``):

* ``energy_rms`` [N]: Gamma_w of thesis Eq. 16 per wheel (rms over time of T gamma), maximum
  over the wheels. The maximum is chosen, as for the thesis' safety objectives (Eq. 8, 10, 12),
  so that the design is judged by its worst-worn wheel; the per-wheel values are kept.
* ``energy_rms_total`` [N]: Eq. 16 applied to the vehicle's total T gamma (sum over wheels).
* ``dissipated_energy`` [J]: integral over time of V times T gamma, summed over wheels.
* ``archard_volume`` [m^3]: Archard's V_w = k N s / H (thesis Eq. 13), summed over wheels, with
  the sliding distance ds = V sqrt(nu_xi^2 + nu_eta^2) dt (the rigid slip of the contact
  patch; spin is left out because its slip averages out over the patch and needs the patch
  size). Creepage includes the elastic micro-slip of the adhesion zone, so this is an upper
  estimate of the true sliding distance.

Time integrals use the trapezoidal rule, so non-uniform output steps are fine.
"""

from __future__ import annotations

import numpy as np

from bogie_cli.errors import InputError
from bogie_cli.post.common import Metric, as_array

__all__ = [
    "wear_number",
    "energy_rms",
    "archard_volume",
    "wear_metrics",
    "DEFAULT_WEAR_COEFFICIENT",
    "DEFAULT_HARDNESS",
]

# Order of magnitude of the mild wear regime of the Jendel (KTH, 2002) wear map for wheel steel,
# k ~ 1e-4 (severe regimes 30e-4 to 400e-4): from memory, not checked against the paper [U].
DEFAULT_WEAR_COEFFICIENT = 1.0e-4  # [1]
# Hardness of wheel steel of about 250-270 HB, i.e. about 2.6 GPa (typical R7/ER7 values; [U]).
DEFAULT_HARDNESS = 2.6e9  # [Pa]


def _wheel_array(x: object, name: str, shape: tuple[int, ...] | None = None) -> np.ndarray:
    arr = as_array(x, name, ndim=3, last=2)
    if shape is not None and arr.shape != shape:
        raise InputError(f"{name} has shape {arr.shape}, expected {shape} like the creep forces",
                         field=name)
    return arr


def _time(time: object, n: int) -> np.ndarray:
    t = as_array(time, "time", ndim=1)
    if t.shape[0] != n or n < 2 or np.any(np.diff(t) <= 0.0):
        raise InputError(f"time must be {n} strictly increasing instants (at least two)",
                         field="time")
    return t


def _trapezoid(values: np.ndarray, t: np.ndarray) -> np.ndarray:
    dt = np.diff(t).reshape((-1,) + (1,) * (values.ndim - 1))
    return np.sum(0.5 * (values[1:] + values[:-1]) * dt, axis=0)


def wear_number(creep_force_longitudinal: np.ndarray, creep_force_lateral: np.ndarray,
                spin_moment: np.ndarray, creepage_longitudinal: np.ndarray,
                creepage_lateral: np.ndarray, creepage_spin: np.ndarray,
                signed: bool = False) -> np.ndarray:
    """Energy dissipated per unit distance at each contact, thesis Eq. 14.

    Parameters
    ----------
    creep_force_longitudinal : array_like
        F_xi [N].
    creep_force_lateral : array_like
        F_eta [N].
    spin_moment : array_like
        M_xi_eta [N m].
    creepage_longitudinal : array_like
        nu_xi [1].
    creepage_lateral : array_like
        nu_eta [1].
    creepage_spin : array_like
        phi_xi_eta [1/m].
    signed : bool
        ``True`` returns Eq. 14 as written (signed sum); ``False`` the sum of absolute terms
        that enters Eq. 16 [-].

    Returns
    -------
    numpy.ndarray
        T gamma, same shape as the inputs [N].
    """
    fx = as_array(creep_force_longitudinal, "creep_force_longitudinal")
    terms = (fx * as_array(creepage_longitudinal, "creepage_longitudinal"),
             as_array(creep_force_lateral, "creep_force_lateral")
             * as_array(creepage_lateral, "creepage_lateral"),
             as_array(spin_moment, "spin_moment") * as_array(creepage_spin, "creepage_spin"))
    if signed:
        return terms[0] + terms[1] + terms[2]
    return np.abs(terms[0]) + np.abs(terms[1]) + np.abs(terms[2])


def energy_rms(time: np.ndarray, wear_number_history: np.ndarray) -> np.ndarray:
    """RMS over time of the wear number, Gamma_w of thesis Eq. 16.

    Parameters
    ----------
    time : array_like
        Instants, strictly increasing, shape (n,) [s].
    wear_number_history : array_like
        T gamma, time along axis 0 [N].

    Returns
    -------
    numpy.ndarray
        sqrt(1/(t_f - t_0) int (T gamma)^2 dt) per channel [N].
    """
    e = as_array(wear_number_history, "wear_number_history")
    t = _time(time, e.shape[0])
    return np.sqrt(_trapezoid(e**2, t) / (t[-1] - t[0]))


def archard_volume(time: np.ndarray, speed: np.ndarray | float, normal_force: np.ndarray,
                   creepage_longitudinal: np.ndarray, creepage_lateral: np.ndarray,
                   wear_coefficient: float | np.ndarray = DEFAULT_WEAR_COEFFICIENT,
                   hardness: float = DEFAULT_HARDNESS) -> np.ndarray:
    """Archard material loss V_w = k N s / H per wheel over the record, thesis Eq. 13.

    Parameters
    ----------
    time : array_like
        Instants, shape (n,) [s].
    speed : float or array_like
        Vehicle speed V, scalar or shape (n,) [m/s].
    normal_force : array_like
        Normal contact force N, shape (n, n_wheelsets, 2) [N].
    creepage_longitudinal, creepage_lateral : array_like
        nu_xi and nu_eta, shape (n, n_wheelsets, 2) [1].
    wear_coefficient : float or array_like
        k, scalar or per sample and wheel (e.g. from a wear map) [1].
    hardness : float
        Hardness H of the softer material [Pa].

    Returns
    -------
    numpy.ndarray
        Worn volume per wheel, shape (n_wheelsets, 2) [m^3].
    """
    n_force = _wheel_array(normal_force, "normal_force")
    t = _time(time, n_force.shape[0])
    nu_x = _wheel_array(creepage_longitudinal, "creepage_longitudinal", n_force.shape)
    nu_y = _wheel_array(creepage_lateral, "creepage_lateral", n_force.shape)
    v = _speed(speed, t.shape[0])
    k = as_array(wear_coefficient, "wear_coefficient")
    if np.any(k < 0.0):
        raise InputError("wear coefficient must be non-negative", field="wear_coefficient")
    if not (np.isfinite(hardness) and hardness > 0.0):
        raise InputError(f"hardness must be a positive pressure in Pa, got {hardness}",
                         field="hardness")
    sliding_rate = v[:, None, None] * np.hypot(nu_x, nu_y)  # [m/s]
    # Tensile normal force (contact lost) does no wear.
    return _trapezoid(k * np.maximum(n_force, 0.0) * sliding_rate, t) / hardness


def _speed(speed: np.ndarray | float, n: int) -> np.ndarray:
    v = as_array(speed, "speed")
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape != (n,) or np.any(v <= 0.0):
        raise InputError(f"speed must be a positive scalar or {n} positive values in m/s",
                         field="speed")
    return v


def wear_metrics(time: np.ndarray, speed: np.ndarray | float,
                 creep_force_longitudinal: np.ndarray, creep_force_lateral: np.ndarray,
                 spin_moment: np.ndarray, creepage_longitudinal: np.ndarray,
                 creepage_lateral: np.ndarray, creepage_spin: np.ndarray,
                 normal_force: np.ndarray,
                 wear_coefficient: float | np.ndarray = DEFAULT_WEAR_COEFFICIENT,
                 hardness: float = DEFAULT_HARDNESS,
                 second_patch: tuple | None = None) -> dict[str, Metric]:
    """Wear metrics of a run: Gamma_w (thesis Eq. 16), dissipated energy and Archard volume.

    Parameters
    ----------
    time : array_like
        Instants, strictly increasing, shape (n,) [s].
    speed : float or array_like
        Vehicle speed, scalar or shape (n,) [m/s].
    creep_force_longitudinal, creep_force_lateral : array_like
        F_xi, F_eta, shape (n, n_wheelsets, 2) [N].
    spin_moment : array_like
        M_xi_eta, shape (n, n_wheelsets, 2) [N m].
    creepage_longitudinal, creepage_lateral : array_like
        nu_xi, nu_eta, shape (n, n_wheelsets, 2) [1].
    creepage_spin : array_like
        phi_xi_eta, shape (n, n_wheelsets, 2) [1/m].
    normal_force : array_like
        N, shape (n, n_wheelsets, 2) [N].
    wear_coefficient : float or array_like
        Archard k [1].
    hardness : float
        Archard H [Pa].
    second_patch : tuple of array_like or None
        A second contact patch per wheel (two-point contact): its F_xi, F_eta [N], M [N m],
        nu_xi, nu_eta [1], phi [1/m] and N [N], each shaped like the creep forces. Its T gamma
        adds to its wheel's before the rms and its Archard volume to the wheel's, as the
        ECF-A post-processor sums the contacts of a wheel.

    Returns
    -------
    dict of str to Metric
        ``energy_rms`` [N], ``energy_rms_total`` [N], ``dissipated_energy`` [J],
        ``archard_volume`` [m^3] (see the module docstring).
    """
    fx = _wheel_array(creep_force_longitudinal, "creep_force_longitudinal")
    shape = fx.shape
    arrays = {name: _wheel_array(value, name, shape) for name, value in (
        ("creep_force_lateral", creep_force_lateral), ("spin_moment", spin_moment),
        ("creepage_longitudinal", creepage_longitudinal), ("creepage_lateral", creepage_lateral),
        ("creepage_spin", creepage_spin), ("normal_force", normal_force))}
    t = _time(time, shape[0])
    v = _speed(speed, shape[0])
    e = wear_number(fx, arrays["creep_force_lateral"], arrays["spin_moment"],
                    arrays["creepage_longitudinal"], arrays["creepage_lateral"],
                    arrays["creepage_spin"])
    patches = [arrays]
    if second_patch is not None:
        second = {name: _wheel_array(value, f"second_patch_{name}", shape) for name, value in zip(
            ("fx", "creep_force_lateral", "spin_moment", "creepage_longitudinal",
             "creepage_lateral", "creepage_spin", "normal_force"), second_patch, strict=True)}
        e = e + wear_number(second["fx"], second["creep_force_lateral"], second["spin_moment"],
                            second["creepage_longitudinal"], second["creepage_lateral"],
                            second["creepage_spin"])
        patches.append(second)
    wheels = [f"wheelset{i}_{side}" for i in range(shape[1]) for side in ("left", "right")]
    per_wheel = energy_rms(t, e)
    total = float(energy_rms(t, e.sum(axis=(1, 2))))
    energy = _trapezoid(v[:, None, None] * e, t)
    volume = sum(archard_volume(t, v, patch["normal_force"], patch["creepage_longitudinal"],
                                patch["creepage_lateral"], wear_coefficient, hardness)
                 for patch in patches)

    def per(values: np.ndarray) -> dict[str, float]:
        return dict(zip(wheels, map(float, values.ravel()), strict=True))

    k_text = ("k per sample" if np.ndim(wear_coefficient) else f"k = {float(wear_coefficient):g}")
    return {
        "energy_rms": Metric(
            float(np.max(per_wheel)), "N", "Gamma_w (thesis Eq. 16): rms over time of "
            "|F_xi nu_xi| + |F_eta nu_eta| + |M phi| per wheel (energy per unit distance), "
            "maximum over wheels", per_point=per(per_wheel)),
        "energy_rms_total": Metric(
            total, "N", "thesis Eq. 16 applied to the sum over all wheels of |F_xi nu_xi| + "
            "|F_eta nu_eta| + |M phi|"),
        "dissipated_energy": Metric(
            float(np.sum(energy)), "J", "integral over time of V (|F_xi nu_xi| + |F_eta nu_eta| "
            "+ |M phi|), summed over wheels", per_point=per(energy)),
        "archard_volume": Metric(
            float(np.sum(volume)), "m^3", f"Archard k N s / H (thesis Eq. 13), {k_text}, "
            f"H = {hardness:g} Pa, ds = V |(nu_xi, nu_eta)| dt, summed over wheels",
            per_point=per(volume)),
    }
