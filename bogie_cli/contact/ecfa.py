"""Three-dimensional wheel/rail contact search by the ECF-A method (thesis Sect. 3.3.3, Fig. 6).

Elastic contact formulation with algebraic equations (Shabana et al., cited as [31, 36] in the
thesis). The rail surface is parameterised by ``(s1r, s2r)`` (longitudinal arc length and lateral
profile coordinate, profile height ``f(s2r)``; thesis Eq. 17-18), the wheel surface by
``(s1w, s2w)`` (lateral profile coordinate and angle about the axle, profile radius
``g(s1w)``; thesis Eq. 19-20). The wheelset pose is ``q = [s y z psi phi theta]`` (thesis Eq. 25)
with the rotation matrix of thesis Eq. 21 (yaw psi about z, then roll phi about x, then pitch
theta about y: ``A = Rz(psi) Rx(phi) Ry(theta)``). The four equations of thesis Eq. 22,

    t1r . r_wr = 0,   t2r . r_wr = 0,   t1w . n_r = 0,   t2w . n_r = 0,

are solved by Newton-Raphson with the analytic Jacobian, from the previous solution (Fig. 6),
and the penetration ``delta = r_wr . n_r`` (thesis Eq. 23; here reported as
``penetration = -delta``, positive in contact) decides whether the pair is in contact.

Conventions (docs/CONVENTIONS.md): track frame x forward, y left, z up. Every wheel is solved in
a *side frame*: the left wheel in the track frame itself, the right wheel in the track frame
mirrored in y (y -> -y, so yaw and roll change sign). In the side frame the wheel's profile
coordinate ``s1w`` and the rail's ``s2r`` both increase *outwards* (away from the track centre),
the wheel profile function is the radius ``g(s1w)`` [m] and the rail profile function the height
``f(s2r)`` [m] above the rail's reference point. Profiles are cubic splines given by knots and
``scipy.interpolate.CubicSpline(...).c`` coefficients, evaluated here in numba.

Sides: each side has its own wheel and rail splines and placement (:class:`TrackGeometry`:
wheel offset from that wheel's flange-back offset, its tape-circle radius, its rail), so worn
or different left and right wheels and rails are solved as they are; :func:`contact_setup`
builds both from the profiles (:class:`ContactSetup`), and the numba loop picks each side's
arrays from pairs. With identical sides the results are bit for bit those of the symmetric
search (tests/unit/test_ecfa_sides.py).

Rail state per sample (:data:`RAIL_STATE`): besides the origin shifts of the irregularities,
each rail head may be rolled (an inclination change, from cross level: see
:func:`bogie_cli.contact.wear_pipeline.rail_offsets`; the rotation ``Rx`` of the profile is
that of :func:`bogie_cli.contact.geometry.place_rail`, counter-clockwise in the (outward, up)
plane of the side frame) and curved in plan. Plan curvature: the track frame is the tangent
frame at the wheelset's track position, so at longitudinal distance x from it a rail of radius
R has moved sideways by ``x^2 / (2 R)``. The contact lies at ``x = -sigma a psi`` (the wheel
centre, a = 0.75 m) plus the lead of the contact on the wheel, ``r0 tan(gamma) psi`` on a
flange (38 mm at psi = 30 mrad, gamma = 70 deg): with R = 150 m and x = 20-60 mm the rail under
the contact moves by 1.3-12 um, above the 1 um threshold below which it would be neglected,
so it is implemented: the rail line is ``y = rail_y + k x^2 / 2`` (parabola of the circle,
error ``x^4 / (8 R^3)`` < 1e-12 m), its tangent ``[1, k x, 0]`` enters Eq. 22 and the normal,
and ``k n_y / 2`` the Hertz coefficient A. On the Manchester geometry (flange contact,
psi = 30 mrad, R = 150 m) the contact moves 16 um along x and 0.3 um on the wheel profile and
A changes by 0.5 %. Second-order effects not included: the rail sections are taken in the y-z
plane of the track frame rather than normal to the curved rail (a difference of order
``R_crown (k x)^2``, 1e-8 m), and cant does not tilt the plan curvature (both < 1e-7 m).

Robustness: damped Newton (step limits and backtracking), a coarse scan of the vertical gap over
the wheel profile to re-seed when Newton fails or jumps, and a cheap probe of the gap every
sample that seeds a further search wherever another part of the wheel (e.g. the flange) comes
close to the rail, so that two-point (tread + flange) contact is found.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.interpolate import CubicSpline

from bogie_cli.errors import InputError, ProfileError

__all__ = [
    "ProfileSpline",
    "TrackGeometry",
    "ContactSearchSettings",
    "ContactSetup",
    "MAX_CONTACTS",
    "RAIL_STATE",
    "spline_eval_nb",
    "rotation_matrix_nb",
    "residual_jacobian_nb",
    "newton_contact_nb",
    "scan_seeds_nb",
    "station_gaps_nb",
    "wheel_contacts_nb",
    "search_history_nb",
    "contact_frame_nb",
    "search_wheelset_history",
    "rigid_contact_pose",
    "side_pose",
    "contact_setup",
    "single_contacts",
    "deepest_contact",
    "max_penetration",
]

#: Contacts kept per wheel (tread and flange; thesis Sect. 3.3.3 allows several candidates).
MAX_CONTACTS = 2
#: Number of unknowns ``s = [s1r, s2r, s1w, s2w]`` of thesis Eq. 22.
N_UNKNOWNS = 4
#: Length of one stored solution record (see :func:`wheel_contacts_nb`).
RECORD = 18
#: Columns of the per-sample rail state of each side, in its side frame (axis 2 of the
#: ``rail_offsets`` of :func:`search_wheelset_history`): rail profile origin lateral and
#: vertical [m], roll of the rail head added to its inclination [rad], plan curvature of the
#: rail line (centre of the curve towards positive side-frame y for > 0) [1/m].
RAIL_STATE = ("lateral", "vertical", "roll", "curvature")


@dataclass(frozen=True)
class ProfileSpline:
    """A profile as a cubic spline ``h(x)`` in the side frame.

    Attributes
    ----------
    knots : ndarray, shape (n,)
        Strictly increasing lateral coordinates, outward positive [m].
    coefficients : ndarray, shape (4, n-1)
        ``CubicSpline.c`` (power basis per interval, highest power first) [m^(1-p)].
    """

    knots: np.ndarray
    coefficients: np.ndarray

    @classmethod
    def from_points(cls, lateral, height, name: str = "profile") -> ProfileSpline:
        """Interpolating cubic spline through profile points.

        Parameters
        ----------
        lateral : array_like
            Lateral coordinates, outward positive; sorted here, near-duplicates dropped [m].
        height : array_like
            Profile function at those points (wheel: radius; rail: height, up positive) [m].
        name : str
            Name used in error messages.
        """
        x = np.asarray(lateral, dtype=float)
        h = np.asarray(height, dtype=float)
        if x.ndim != 1 or x.shape != h.shape or x.size < 4:
            raise ProfileError(f"{name}: expected at least 4 (lateral, height) points.")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(h))):
            raise ProfileError(f"{name}: profile points must be finite numbers.")
        order = np.argsort(x, kind="stable")
        x, h = x[order], h[order]
        # Points closer than 1 micrometre laterally make the spline ill-conditioned (near-vertical
        # parts of measured profiles); keep the first of each cluster.
        keep = np.concatenate(([True], np.diff(x) > 1.0e-6))
        x, h = x[keep], h[keep]
        if x.size < 4:
            raise ProfileError(f"{name}: fewer than 4 distinct lateral coordinates.")
        spline = CubicSpline(x, h, bc_type="natural")
        return cls(np.ascontiguousarray(x), np.ascontiguousarray(spline.c))

    def __call__(self, lateral, derivative: int = 0) -> np.ndarray:
        """Evaluate the spline (or its first/second derivative) at ``lateral`` [m]."""
        x = np.atleast_1d(np.asarray(lateral, dtype=float))
        out = np.empty((x.size, 3))
        for i in range(x.size):
            out[i] = spline_eval_nb(self.knots, self.coefficients, x[i])
        return out[:, derivative].reshape(np.shape(lateral))


@dataclass(frozen=True)
class TrackGeometry:
    """Where one wheel and its rail sit, in that wheel's side frame (one per side).

    Attributes
    ----------
    wheel_offset : float
        Lateral distance ``L`` from the wheelset centre to the wheel profile origin (tape circle)
        (thesis Eq. 20) [m].
    rail_lateral : float
        Lateral position of the rail profile origin from the track centre at nominal gauge [m].
    rail_vertical : float
        Height of the rail profile origin relative to the wheelset centre's nominal height, so
        that a centred wheelset at z = 0 touches both rails with zero penetration [m].
    rail_inclination : float
        Inward rotation of the rail profile (e.g. 0.025 for 1:40; 0 for a profile already
        canted) [rad].
    nominal_rolling_radius : float
        Wheel radius at the tape circle ``r0`` (``g(0)``) [m].
    rail_contact_lateral, rail_contact_vertical : float or None
        Point of the rail touched by the centred wheelset, in the side frame (set by
        :func:`contact_setup`): the pivot about which cross level rolls the rail head, and
        half of the lever of the cross-level angle. None: ``(wheel_offset, rail_vertical)``,
        the rail below the tape circle at the origin's height [m].
    """

    wheel_offset: float
    rail_lateral: float
    rail_vertical: float
    rail_inclination: float
    nominal_rolling_radius: float
    rail_contact_lateral: float | None = None
    rail_contact_vertical: float | None = None

    def rail_contact_point(self) -> tuple[float, float]:
        """``(lateral, vertical)`` of the rail roll's pivot in the side frame [m]."""
        lateral = self.wheel_offset if self.rail_contact_lateral is None \
            else self.rail_contact_lateral
        vertical = self.rail_vertical if self.rail_contact_vertical is None \
            else self.rail_contact_vertical
        return float(lateral), float(vertical)


@dataclass(frozen=True)
class ContactSearchSettings:
    """Numerical settings of the search (defaults suit profiles in metres).

    Attributes
    ----------
    tolerance : float
        Newton convergence on the step size in s [m] (angles scaled by r0) [m].
    max_iterations : int
        Newton iterations before declaring failure [-].
    jump_distance : float
        A converged solution farther than this from its seed on the wheel profile counts as a
        jump and triggers a re-seeding scan [m].
    distinct_distance : float
        Two solutions closer than this on the wheel profile are the same contact [m].
    scan_step : float
        Spacing of the coarse re-seeding scan over the wheel profile [m].
    probe_step : float
        Spacing of the per-sample probe for newly arising contacts [m].
    probe_gap : float
        Vertical gap below which a probe minimum seeds Newton (about three times the normal
        gap on a 70 deg flange) [m].
    min_lateral_curvature : float
        Floor of the lateral Hertz gap coefficient B (half the curvature sum) for nearly
        conformal contact [1/m].
    """

    tolerance: float = 1.0e-11
    max_iterations: int = 25
    jump_distance: float = 3.0e-3
    distinct_distance: float = 1.0e-3
    scan_step: float = 0.5e-3
    probe_step: float = 0.5e-3
    probe_gap: float = 1.0e-3
    min_lateral_curvature: float = 0.05


# ---------------------------------------------------------------------------------------------
# numba kernels
# ---------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _spline_interval_nb(knots, x):
    """Index ``i`` of the knot interval [knots[i], knots[i + 1]] holding ``x`` (clamped to the
    first/last interval outside the knots) [-]."""
    n = knots.size
    if x <= knots[0]:
        return 0
    if x >= knots[n - 1]:
        return n - 2
    # Guess from a uniform spacing (exact for resampled profiles), then walk to the interval:
    # O(1) for uniform knots, still correct for any increasing knots.
    i = int((x - knots[0]) / (knots[n - 1] - knots[0]) * (n - 1))
    if i > n - 2:
        i = n - 2
    while i < n - 2 and knots[i + 1] <= x:
        i += 1
    while i > 0 and knots[i] > x:
        i -= 1
    return i


@njit(cache=True)
def spline_eval_nb(knots, coefficients, x):
    """Value, first and second derivative of a cubic spline at ``x``.

    Beyond the end knots the end polynomials are continued (the caller checks the range).

    Parameters
    ----------
    knots : ndarray, shape (n,)
        Strictly increasing breakpoints [m].
    coefficients : ndarray, shape (4, n-1)
        ``CubicSpline.c`` [m^(1-p)].
    x : float
        Evaluation point [m].

    Returns
    -------
    tuple of float
        ``(h, dh/dx, d2h/dx2)`` [m], [-], [1/m].
    """
    i = _spline_interval_nb(knots, x)
    dx = x - knots[i]
    c0 = coefficients[0, i]
    c1 = coefficients[1, i]
    c2 = coefficients[2, i]
    c3 = coefficients[3, i]
    h = ((c0 * dx + c1) * dx + c2) * dx + c3
    d1 = (3.0 * c0 * dx + 2.0 * c1) * dx + c2
    d2 = 6.0 * c0 * dx + 2.0 * c1
    return h, d1, d2


@njit(cache=True)
def rotation_matrix_nb(yaw, roll, pitch):
    """Rotation matrix of thesis Eq. 21, ``A = Rz(yaw) Rx(roll) Ry(pitch)``.

    Parameters
    ----------
    yaw : float
        Yaw angle psi about z [rad].
    roll : float
        Roll angle phi about x [rad].
    pitch : float
        Pitch angle theta about y [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        Body-to-track rotation [-].
    """
    cs = math.cos(yaw)
    ss = math.sin(yaw)
    cf = math.cos(roll)
    sf = math.sin(roll)
    ct = math.cos(pitch)
    st = math.sin(pitch)
    a = np.empty((3, 3))
    a[0, 0] = cs * ct - ss * sf * st
    a[0, 1] = -ss * cf
    a[0, 2] = cs * st + ss * sf * ct
    a[1, 0] = ss * ct + cs * sf * st
    a[1, 1] = cs * cf
    a[1, 2] = ss * st - cs * sf * ct
    a[2, 0] = -cf * st
    a[2, 1] = sf
    a[2, 2] = cf * ct
    return a


@njit(cache=True)
def _matvec(a, x0, x1, x2, out):
    for i in range(3):
        out[i] = a[i, 0] * x0 + a[i, 1] * x1 + a[i, 2] * x2


@njit(cache=True)
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def residual_jacobian_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                         wheel_knots, wheel_coef, rail_knots, rail_coef, residual, jacobian,
                         curvature=0.0):
    """Residual of thesis Eq. 22 and its analytic Jacobian in the side frame.

    Parameters
    ----------
    s : ndarray, shape (4,)
        Surface parameters ``[s1r, s2r, s1w, s2w]`` [m, m, m, rad].
    centre : ndarray, shape (3,)
        Wheelset centre ``R^w`` in the side frame [m].
    rot : ndarray, shape (3, 3)
        Rotation ``A^w`` of thesis Eq. 21 in the side frame [-].
    wheel_offset : float
        ``L`` of thesis Eq. 20 [m].
    rail_y, rail_z : float
        Rail profile origin in the side frame [m].
    inclination : float
        Inward rail inclination [rad].
    wheel_knots, wheel_coef, rail_knots, rail_coef : ndarray
        Profile splines (see :class:`ProfileSpline`) [m].
    residual : ndarray, shape (4,)
        Output: the four equations [m, m, -, m].
    jacobian : ndarray, shape (4, 4)
        Output: d residual / d s.
    curvature : float
        Plan curvature ``k`` of the rail in the side frame (centre of the curve towards
        positive side-frame y for ``k > 0``): the rail line is ``y = rail_y + k s1r^2 / 2``
        (see the module docstring) [1/m].

    Returns
    -------
    float
        ``delta = r_wr . n_r`` of thesis Eq. 23 with the unit rail normal (< 0 in contact) [m].
    """
    # Scalars rather than ten small arrays per call (the allocations cost about as much as
    # the arithmetic); every expression is the former one, in the same order.
    ca = math.cos(inclination)
    sa = math.sin(inclination)
    u = s[1]
    f, fp, fpp = spline_eval_nb(rail_knots, rail_coef, u)
    w = s[2]
    g, gp, gpp = spline_eval_nb(wheel_knots, wheel_coef, w)
    sb = math.sin(s[3])
    cb = math.cos(s[3])
    # Rail (thesis Eq. 17-18): r_r = [s1r, rail_y + k s1r^2/2, rail_z] + Rx(alpha) [0, u, f(u)],
    # tangents t1r = [1, k s1r, 0], t2r = Rx(alpha) [0, 1, f']. Every curvature term is added
    # last, so that k = 0 reproduces the straight rail bit for bit.
    ks = curvature * s[0]
    rr1 = rail_y + ca * u - sa * f + 0.5 * ks * s[0]
    rr2 = rail_z + sa * u + ca * f
    t2r0 = 0.0
    t2r1 = ca - sa * fp
    t2r2 = sa + ca * fp
    dt2r1 = -sa * fpp
    dt2r2 = ca * fpp
    nr0 = ks * t2r2  # unnormalised outward normal t1r x t2r
    nr1 = -ca * fp - sa
    nr2 = -sa * fp + ca
    dnr0 = ks * dt2r2  # d nr / d s2r (d nr / d s1r = [k t2r_z, 0, 0])
    dnr1 = -ca * fpp
    dnr2 = -sa * fpp
    # Wheel (thesis Eq. 19-20): r_w = R + A [g sin b, L + w, -g cos b]; rows of A times the
    # body-frame vectors as _matvec.
    x0 = g * sb
    x1 = wheel_offset + w
    x2 = -g * cb
    rw0 = rot[0, 0] * x0 + rot[0, 1] * x1 + rot[0, 2] * x2
    rw1 = rot[1, 0] * x0 + rot[1, 1] * x1 + rot[1, 2] * x2
    rw2 = rot[2, 0] * x0 + rot[2, 1] * x1 + rot[2, 2] * x2
    rw0 += centre[0]
    rw1 += centre[1]
    rw2 += centre[2]
    x0 = gp * sb
    x2 = -gp * cb
    t1w0 = rot[0, 0] * x0 + rot[0, 1] * 1.0 + rot[0, 2] * x2
    t1w1 = rot[1, 0] * x0 + rot[1, 1] * 1.0 + rot[1, 2] * x2
    t1w2 = rot[2, 0] * x0 + rot[2, 1] * 1.0 + rot[2, 2] * x2
    x0 = g * cb
    x2 = g * sb
    t2w0 = rot[0, 0] * x0 + rot[0, 1] * 0.0 + rot[0, 2] * x2
    t2w1 = rot[1, 0] * x0 + rot[1, 1] * 0.0 + rot[1, 2] * x2
    t2w2 = rot[2, 0] * x0 + rot[2, 1] * 0.0 + rot[2, 2] * x2
    x0 = gpp * sb
    x2 = -gpp * cb
    d110 = rot[0, 0] * x0 + rot[0, 1] * 0.0 + rot[0, 2] * x2
    d111 = rot[1, 0] * x0 + rot[1, 1] * 0.0 + rot[1, 2] * x2
    d112 = rot[2, 0] * x0 + rot[2, 1] * 0.0 + rot[2, 2] * x2
    x0 = gp * cb
    x2 = gp * sb
    d120 = rot[0, 0] * x0 + rot[0, 1] * 0.0 + rot[0, 2] * x2
    d121 = rot[1, 0] * x0 + rot[1, 1] * 0.0 + rot[1, 2] * x2
    d122 = rot[2, 0] * x0 + rot[2, 1] * 0.0 + rot[2, 2] * x2
    x0 = -g * sb
    x2 = g * cb
    d220 = rot[0, 0] * x0 + rot[0, 1] * 0.0 + rot[0, 2] * x2
    d221 = rot[1, 0] * x0 + rot[1, 1] * 0.0 + rot[1, 2] * x2
    d222 = rot[2, 0] * x0 + rot[2, 1] * 0.0 + rot[2, 2] * x2
    e0 = rw0 - s[0]
    e1 = rw1 - rr1
    e2 = rw2 - rr2
    residual[0] = e0 + ks * e1
    residual[1] = t2r1 * e1 + t2r2 * e2
    residual[2] = t1w0 * nr0 + t1w1 * nr1 + t1w2 * nr2
    residual[3] = t2w0 * nr0 + t2w1 * nr1 + t2w2 * nr2
    # d r_r / d s1r = t1r, d r_r / d s2r = t2r, d r_w / d s1w = t1w, d r_w / d s2w = t2w.
    jacobian[0, 0] = -1.0 + curvature * (e1 - ks * s[0])
    jacobian[0, 1] = 0.0 - ks * t2r1
    jacobian[0, 2] = t1w0 + ks * t1w1
    jacobian[0, 3] = t2w0 + ks * t2w1
    jacobian[1, 0] = 0.0 - ks * t2r1
    jacobian[1, 1] = dt2r1 * e1 + dt2r2 * e2 - (t2r1 * t2r1 + t2r2 * t2r2)
    jacobian[1, 2] = t2r0 * t1w0 + t2r1 * t1w1 + t2r2 * t1w2
    jacobian[1, 3] = t2r0 * t2w0 + t2r1 * t2w1 + t2r2 * t2w2
    jacobian[2, 0] = 0.0 + t1w0 * curvature * t2r2
    jacobian[2, 1] = t1w0 * dnr0 + t1w1 * dnr1 + t1w2 * dnr2
    jacobian[2, 2] = d110 * nr0 + d111 * nr1 + d112 * nr2
    jacobian[2, 3] = d120 * nr0 + d121 * nr1 + d122 * nr2
    jacobian[3, 0] = 0.0 + t2w0 * curvature * t2r2
    jacobian[3, 1] = t2w0 * dnr0 + t2w1 * dnr1 + t2w2 * dnr2
    jacobian[3, 2] = d120 * nr0 + d121 * nr1 + d122 * nr2
    jacobian[3, 3] = d220 * nr0 + d221 * nr1 + d222 * nr2
    norm = math.sqrt(nr0 * nr0 + nr1 * nr1 + nr2 * nr2)
    return (e0 * nr0 + e1 * nr1 + e2 * nr2) / norm


@njit(cache=True)
def _solve4(a, b, x):
    """Solve the 4x4 system a x = b by Gaussian elimination with partial pivoting.

    Returns False when the matrix is numerically singular. ``a`` and ``b`` are overwritten.
    """
    n = 4
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        if big < 1.0e-300:
            return False
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        for i in range(k + 1, n):
            m = a[i, k] / a[k, k]
            for j in range(k, n):
                a[i, j] -= m * a[k, j]
            b[i] -= m * b[k]
    for k in range(n - 1, -1, -1):
        acc = b[k]
        for j in range(k + 1, n):
            acc -= a[k, j] * x[j]
        x[k] = acc / a[k, k]
        if not math.isfinite(x[k]):
            return False
    return True


@njit(cache=True)
def _residual_norm(r, scale):
    # Equations 0, 1 are distances [m]; 2 is dimensionless, 3 scales with the radius.
    return math.sqrt(r[0] * r[0] + r[1] * r[1] + (r[2] * scale) ** 2 + r[3] * r[3])


@njit(cache=True)
def _newton_core_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                    wheel_knots, wheel_coef, rail_knots, rail_coef, tolerance, max_iterations,
                    curvature):
    """Damped Newton-Raphson core of :func:`newton_contact_nb` (no range check)."""
    r = np.empty(4)
    jac = np.empty((4, 4))
    step = np.empty(4)
    trial = np.empty(4)
    r_try = np.empty(4)
    jac_try = np.empty((4, 4))
    scale = 0.5  # typical wheel radius: makes equation 2 comparable to metres
    delta = residual_jacobian_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                 wheel_knots, wheel_coef, rail_knots, rail_coef, r, jac,
                                 curvature)
    norm = _residual_norm(r, scale)
    converged = False
    iterations = 0
    relaxed = 0
    for _ in range(max_iterations):
        iterations += 1
        rhs = np.empty(4)
        for i in range(4):
            rhs[i] = -r[i]
        if not _solve4(jac, rhs, step):
            break
        # Step limits: 2 mm along the profiles, 0.05 rad in wheel angle, 5 mm along the rail.
        lim = 1.0
        if abs(step[1]) * lim > 2.0e-3:
            lim = 2.0e-3 / abs(step[1])
        if abs(step[2]) * lim > 2.0e-3:
            lim = 2.0e-3 / abs(step[2])
        if abs(step[3]) * lim > 0.05:
            lim = 0.05 / abs(step[3])
        if abs(step[0]) * lim > 5.0e-3:
            lim = 5.0e-3 / abs(step[0])
        accepted = False
        for _ in range(8):
            for i in range(4):
                trial[i] = s[i] + lim * step[i]
            d_try = residual_jacobian_nb(trial, centre, rot, wheel_offset, rail_y, rail_z,
                                         inclination, wheel_knots, wheel_coef, rail_knots,
                                         rail_coef, r_try, jac_try, curvature)
            n_try = _residual_norm(r_try, scale)
            if n_try <= norm * (1.0 - 1.0e-4 * lim) or n_try < 1.0e-14:
                accepted = True
                break
            # Non-monotone safeguard: Newton may raise the residual for a few steps on its way
            # (curved flange flanks); allow that a limited number of times while it stays
            # within a factor 10, otherwise backtrack.
            if relaxed < 6 and n_try < 10.0 * norm:
                relaxed += 1
                accepted = True
                break
            lim *= 0.5
        if not accepted:
            # No descent along the Newton direction: accept the tiny step only if already
            # converged in the step sense, else give up (caller re-seeds).
            size = math.sqrt(step[0] ** 2 + step[1] ** 2 + step[2] ** 2 + (scale * step[3]) ** 2)
            if size < 1.0e3 * tolerance:
                converged = True
            break
        for i in range(4):
            s[i] = trial[i]
            r[i] = r_try[i]
            for j in range(4):
                jac[i, j] = jac_try[i, j]
        delta = d_try
        norm = n_try
        size = lim * math.sqrt(step[0] ** 2 + step[1] ** 2 + step[2] ** 2
                               + (scale * step[3]) ** 2)
        if size < tolerance:
            converged = True
            break
    return converged, delta, iterations


@njit(cache=True)
def _in_range(s, wheel_knots, rail_knots):
    return (wheel_knots[0] <= s[2] <= wheel_knots[wheel_knots.size - 1]
            and rail_knots[0] <= s[1] <= rail_knots[rail_knots.size - 1] and abs(s[3]) <= 0.5)


@njit(cache=True)
def _levenberg_marquardt_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                            wheel_knots, wheel_coef, rail_knots, rail_coef, max_iterations,
                            curvature):
    """Levenberg-Marquardt on thesis Eq. 22 (fallback for nearly conformal contact).

    Where the wheel and rail curvatures almost match (S1002 flange root on the UIC60 gauge
    corner, both about R13) the Jacobian is nearly singular and Newton cycles; the damped
    normal equations ``(J^T W J + lam diag) ds = -J^T W r`` always descend.
    """
    r = np.empty(4)
    jac = np.empty((4, 4))
    r_try = np.empty(4)
    jac_try = np.empty((4, 4))
    trial = np.empty(4)
    weight = np.array([1.0, 1.0, 0.25, 1.0])  # equation 2 is a slope: scale as in Newton
    delta = residual_jacobian_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                 wheel_knots, wheel_coef, rail_knots, rail_coef, r, jac,
                                 curvature)
    norm = _residual_norm(r, 0.5)
    lam = 1.0e-3
    for it in range(max_iterations):
        if norm < 1.0e-13:
            return True, delta, it
        a = np.empty((4, 4))
        g = np.empty(4)
        for i in range(4):
            g[i] = 0.0
            for k in range(4):
                g[i] -= jac[k, i] * weight[k] * r[k]
            for j in range(4):
                acc = 0.0
                for k in range(4):
                    acc += jac[k, i] * weight[k] * jac[k, j]
                a[i, j] = acc
        improved = False
        for _ in range(12):
            m = a.copy()
            rhs = g.copy()
            for i in range(4):
                m[i, i] *= 1.0 + lam
            step = np.empty(4)
            if not _solve4(m, rhs, step):
                lam *= 10.0
                continue
            for i in range(4):
                trial[i] = s[i] + step[i]
            d_try = residual_jacobian_nb(trial, centre, rot, wheel_offset, rail_y, rail_z,
                                         inclination, wheel_knots, wheel_coef, rail_knots,
                                         rail_coef, r_try, jac_try, curvature)
            n_try = _residual_norm(r_try, 0.5)
            if n_try < norm:
                improved = True
                lam = max(lam / 3.0, 1.0e-12)
                break
            lam *= 4.0
        if not improved:
            return norm < 1.0e-12, delta, it
        for i in range(4):
            s[i] = trial[i]
            r[i] = r_try[i]
            for j in range(4):
                jac[i, j] = jac_try[i, j]
        delta = d_try
        norm = n_try
    return norm < 1.0e-12, delta, max_iterations


@njit(cache=True)
def newton_contact_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                      wheel_knots, wheel_coef, rail_knots, rail_coef, tolerance, max_iterations,
                      curvature=0.0):
    """Solve thesis Eq. 22 from the guess ``s`` (updated in place): damped Newton-Raphson,
    with Levenberg-Marquardt from the same guess when Newton does not converge.

    Newton's steps are limited (2 mm on the profiles, 0.05 rad in angle) and halved while the
    residual grows (backtracking), which keeps the iteration on the branch of the seed; a few
    non-monotone steps (residual up to 10 times larger) are allowed, as plain Newton needs
    them on strongly curved profile parts.

    Parameters
    ----------
    s : ndarray, shape (4,)
        Initial guess, overwritten with the solution [m, m, m, rad].
    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef, \
rail_knots, rail_coef
        As in :func:`residual_jacobian_nb`.
    tolerance : float
        Convergence threshold on the scaled step [m].
    max_iterations : int
        Iteration limit [-].
    curvature : float
        Plan curvature of the rail in the side frame (see :func:`residual_jacobian_nb`) [1/m].

    Returns
    -------
    converged : bool
        True when a solution inside both profiles' ranges was found.
    delta : float
        ``r_wr . n_r`` at the solution (thesis Eq. 23; < 0 in contact) [m].
    iterations : int
        Iterations used (Newton plus Levenberg-Marquardt) [-].
    """
    seed = s.copy()
    ok, delta, it = _newton_core_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                    wheel_knots, wheel_coef, rail_knots, rail_coef, tolerance,
                                    max_iterations, curvature)
    if ok and _in_range(s, wheel_knots, rail_knots):
        return True, delta, it
    for i in range(4):
        s[i] = seed[i]
    ok, delta, it2 = _levenberg_marquardt_nb(s, centre, rot, wheel_offset, rail_y, rail_z,
                                             inclination, wheel_knots, wheel_coef, rail_knots,
                                             rail_coef, 2 * max_iterations, curvature)
    return ok and _in_range(s, wheel_knots, rail_knots), delta, it + it2


@njit(cache=True)
def _station_gap_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                    wheel_coef, rail_knots, rail_coef, w, beta, curvature):
    """Vertical gap between the wheel circle point (w, beta) and the rail surface below it.

    Returns ``(gap [m], x [m], s2r [m])``; the gap is 1e9 when the point is off the rail.
    """
    return _station_gap_sc_nb(centre, rot, wheel_offset, rail_y, rail_z, math.cos(inclination),
                              math.sin(inclination), wheel_knots, wheel_coef, rail_knots,
                              rail_coef, w, math.sin(beta), math.cos(beta), curvature)


@njit(cache=True, inline="always")
def _spline_value_nb(knots, coefficients, x):
    """The value ``h`` of :func:`spline_eval_nb` (same interval, same arithmetic), inlined into
    the probe's loop: a call per evaluation cost about as much as the evaluation [m]."""
    i = _spline_interval_nb(knots, x)
    dx = x - knots[i]
    return ((coefficients[0, i] * dx + coefficients[1, i]) * dx + coefficients[2, i]) * dx \
        + coefficients[3, i]


@njit(cache=True, inline="always")
def _station_gap_sc_nb(centre, rot, wheel_offset, rail_y, rail_z, ca, sa, wheel_knots,
                       wheel_coef, rail_knots, rail_coef, w, sb, cb, curvature):
    """:func:`_station_gap_nb` with the sines and cosines precomputed (the probe's hot loop,
    inlined there with its spline evaluations)."""
    g = _spline_value_nb(wheel_knots, wheel_coef, w)
    lat = wheel_offset + w
    px = centre[0] + rot[0, 0] * g * sb + rot[0, 1] * lat - rot[0, 2] * g * cb
    py = centre[1] + rot[1, 0] * g * sb + rot[1, 1] * lat - rot[1, 2] * g * cb
    pz = centre[2] + rot[2, 0] * g * sb + rot[2, 1] * lat - rot[2, 2] * g * cb
    # The rail line at x (plan curvature), then the rail coordinate below the point:
    # ry + ca u - sa f(u) = y, by fixed point.
    ry = rail_y + 0.5 * curvature * px * px
    u = (py - ry) / ca
    if sa != 0.0:
        u_lo = rail_knots[0]
        u_hi = rail_knots[rail_knots.size - 1]
        for _ in range(3):
            # The cubic extrapolated beyond the rail's ends is meaningless (tens of metres a
            # few mm past a steep gauge face): a point beside the rail head would otherwise be
            # pulled back onto it with a spurious gap of -20 mm (flange tips over a rolled rail).
            f = _spline_value_nb(rail_knots, rail_coef, min(max(u, u_lo), u_hi))
            u = (py - ry + sa * f) / ca
    if u < rail_knots[0] or u > rail_knots[rail_knots.size - 1]:
        return 1.0e9, px, u
    f = _spline_value_nb(rail_knots, rail_coef, u)
    return pz - (rail_z + sa * u + ca * f), px, u


@njit(cache=True)
def _station_gap_yawed_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                          wheel_coef, rail_knots, rail_coef, w, beta0, curvature):
    """Vertical gap at wheel station ``w``, minimised over the wheel angle.

    Under yaw the point of a wheel circle closest to a sloping rail is not its lowest point:
    with the rail slope ``k = dz/dy`` below the point, the gap ``z(beta) - f(y(beta))`` is
    stationary at ``tan(beta) = -(A20 - k A10) / (A22 - k A12)`` (two fixed-point passes), which
    moves a flange contact by millimetres ahead of or behind the axle.

    Returns ``(gap [m], x [m], s2r [m], beta [rad])``.
    """
    ca = math.cos(inclination)
    sa = math.sin(inclination)
    beta = beta0
    gap, x, u = _station_gap_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                wheel_knots, wheel_coef, rail_knots, rail_coef, w, beta,
                                curvature)
    for _ in range(2):
        if gap >= 1.0e8:
            break
        _, fp, _ = spline_eval_nb(rail_knots, rail_coef, u)
        k = (sa + ca * fp) / (ca - sa * fp)
        beta = math.atan2(-(rot[2, 0] - k * rot[1, 0]), rot[2, 2] - k * rot[1, 2])
        gap, x, u = _station_gap_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                    wheel_knots, wheel_coef, rail_knots, rail_coef, w, beta,
                                    curvature)
    return gap, x, u, beta


@njit(cache=True)
def station_gaps_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                    wheel_coef, rail_knots, rail_coef, stations, curvature=0.0):
    """Vertical gap of each wheel station's circle to the rail below it, minimised over the angle.

    :func:`_station_gap_yawed_nb` at every station, started from the lowest point of a wheel
    circle (as :func:`scan_seeds_nb`).

    Parameters
    ----------
    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef, \
rail_knots, rail_coef
        As in :func:`residual_jacobian_nb`.
    stations : ndarray, shape (m,)
        Wheel profile coordinates ``s1w`` [m].
    curvature : float
        Plan curvature of the rail in the side frame (see :func:`residual_jacobian_nb`) [1/m].

    Returns
    -------
    ndarray, shape (m,)
        Vertical gap in the side frame, 1e9 where the point is off the rail [m].
    """
    beta = math.atan2(-rot[2, 0], rot[2, 2])  # lowest point of a wheel circle
    gaps = np.empty(stations.size)
    for j in range(stations.size):
        gaps[j], _, _, _ = _station_gap_yawed_nb(
            centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef,
            rail_knots, rail_coef, stations[j], beta, curvature)
    return gaps


@njit(cache=True)
def scan_seeds_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                  wheel_coef, rail_knots, rail_coef, step, seeds, curvature=0.0):
    """Coarse 2-D scan of the gap to re-seed Newton (lowest wheel point per profile station).

    For wheel stations ``s1w`` every ``step``, the lowest point of that wheel circle (the angle
    ``s2w`` minimising z) is put above the rail and the vertical gap to the rail surface is
    evaluated; the deepest local minima of the gap become seeds.

    Parameters
    ----------
    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef, \
rail_knots, rail_coef
        As in :func:`residual_jacobian_nb`.
    step : float
        Station spacing on the wheel profile [m].
    seeds : ndarray, shape (k, 4)
        Output: up to k seeds ``[s1r, s2r, s1w, s2w]``, deepest first.
    curvature : float
        Plan curvature of the rail in the side frame (see :func:`residual_jacobian_nb`) [1/m].

    Returns
    -------
    int
        Number of seeds written.
    """
    nw = wheel_knots.size
    w0 = wheel_knots[0]
    w1 = wheel_knots[nw - 1]
    nst = int((w1 - w0) / step) + 1
    if nst < 3:
        nst = 3
    h = (w1 - w0) / (nst - 1)
    beta = math.atan2(-rot[2, 0], rot[2, 2])  # lowest point of a wheel circle
    gap = np.empty(nst)
    xs = np.empty(nst)
    us = np.empty(nst)
    betas = np.empty(nst)
    for j in range(nst):
        gap[j], xs[j], us[j], betas[j] = _station_gap_yawed_nb(
            centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef,
            rail_knots, rail_coef, w0 + j * h, beta, curvature)
    k = seeds.shape[0]
    count = 0
    used = np.zeros(nst, dtype=np.bool_)
    for _ in range(k):
        best = -1
        best_gap = 1.0e8
        for j in range(nst):
            if used[j] or gap[j] >= best_gap:
                continue
            left = gap[j - 1] if j > 0 else 1.0e9
            right = gap[j + 1] if j < nst - 1 else 1.0e9
            if gap[j] <= left and gap[j] <= right:
                best = j
                best_gap = gap[j]
        if best < 0:
            break
        # Exclude the neighbourhood of this minimum (2 mm) before looking for the next.
        span = int(2.0e-3 / h) + 1
        for j in range(max(0, best - span), min(nst, best + span + 1)):
            used[j] = True
        seeds[count, 0] = xs[best]
        seeds[count, 1] = us[best]
        seeds[count, 2] = w0 + best * h
        seeds[count, 3] = betas[best]
        count += 1
    return count


@njit(cache=True)
def contact_frame_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                     wheel_knots, wheel_coef, rail_knots, rail_coef, min_lateral_curvature,
                     record, curvature=0.0):
    """Contact point, rail frame, rolling radius, contact angle and Hertz curvatures.

    Everything is in the side frame (the caller mirrors the right wheel back).

    Parameters
    ----------
    s : ndarray, shape (4,)
        Converged surface parameters [m, m, m, rad].
    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef, \
rail_knots, rail_coef
        As in :func:`residual_jacobian_nb`.
    min_lateral_curvature : float
        Floor of the lateral curvature sum for conformal contact [1/m].
    record : ndarray, shape (18,)
        Output: ``[s1r, s2r, s1w, s2w, penetration, px, py, pz, nx, ny, nz, rolling_radius,
        wheel_lateral, contact_angle, curvature_x, curvature_y, rail_lateral, valid]`` with the
        point on the rail surface [m], the unit outward rail normal, ``g(s1w)`` [m], the
        wheel-frame lateral position ``L + s1w`` [m], the contact angle [rad] (positive when
        the normal leans towards the track centre), the Hertz gap coefficients A, B (gap
        ``A x^2 + B y^2``, half the curvature sums, as in :mod:`contact.hertz`) [1/m] and the
        rail profile coordinate [m].
    curvature : float
        Plan curvature of the rail in the side frame (see :func:`residual_jacobian_nb`) [1/m].
    """
    r = np.empty(4)
    jac = np.empty((4, 4))
    delta = residual_jacobian_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                 wheel_knots, wheel_coef, rail_knots, rail_coef, r, jac,
                                 curvature)
    ca = math.cos(inclination)
    sa = math.sin(inclination)
    u = s[1]
    f, fp, fpp = spline_eval_nb(rail_knots, rail_coef, u)
    g, gp, gpp = spline_eval_nb(wheel_knots, wheel_coef, s[2])
    ks = curvature * s[0]
    nx = ks * (sa + ca * fp)  # t1r x t2r with t1r = [1, k s1r, 0]
    ny = -ca * fp - sa
    nz = -sa * fp + ca
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    nx /= norm
    ny /= norm
    nz /= norm
    for i in range(4):
        record[i] = s[i]
    record[4] = -delta
    record[5] = s[0]
    record[6] = rail_y + ca * u - sa * f + 0.5 * ks * s[0]
    record[7] = rail_z + sa * u + ca * f
    record[8] = nx
    record[9] = ny
    record[10] = nz
    record[11] = g
    record[12] = wheel_offset + s[2]
    record[13] = math.atan2(-ny, nz)
    # Hertz gap coefficients A, B of the gap A x^2 + B y^2 (contact.hertz), i.e. half the
    # curvature sums: rolling direction, wheel circle seen along the normal (Meusnier:
    # cos(angle between the normal and the wheel's radial direction)/r; the wheel frame's
    # angle, so roll does not enter), and the rail's plan curvature seen along the normal
    # (the rail line bends by k x^2/2 towards +y: the gap loses k ny x^2/2; 0.5 % of A on
    # the Manchester flange at psi = 30 mrad, R = 150 m, module docstring); lateral
    # direction, convex profile curvatures of both bodies.
    sb = math.sin(s[3])
    cb = math.cos(s[3])
    radial_y = rot[1, 0] * sb - rot[1, 2] * cb
    radial_z = rot[2, 0] * sb - rot[2, 2] * cb
    cos_contact = abs(radial_y * ny + radial_z * nz)
    curvature_x = 0.5 * cos_contact / g - 0.5 * curvature * ny
    kappa_rail = -fpp / (1.0 + fp * fp) ** 1.5
    kappa_wheel = -gpp / (1.0 + gp * gp) ** 1.5
    curvature_y = 0.5 * (kappa_rail + kappa_wheel)
    if curvature_y < min_lateral_curvature:
        curvature_y = min_lateral_curvature
    record[14] = curvature_x
    record[15] = curvature_y
    record[16] = u
    record[17] = 1.0


@njit(cache=True)
def wheel_contacts_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                      wheel_knots, wheel_coef, rail_knots, rail_coef, tracked, n_tracked,
                      warm_start, tolerance, max_iterations, jump_distance, distinct_distance,
                      scan_step, probe_step, probe_gap, min_lateral_curvature, out,
                      curvature=0.0, probe=True):
    """All contacts of one wheel at one instant (the per-sample step of thesis Fig. 6).

    1. Newton from each solution of the previous sample (Fig. 6), in or out of contact.
    2. A cheap probe of the vertical gap every ``probe_step`` over the wheel profile: each
       local minimum closer than ``probe_gap`` to the rail and not near a known solution seeds
       Newton (so that a new contact, e.g. on the flange, is found when it arises).
    3. When the deepest previous solution fails to converge or jumps, or nothing is known yet,
       a finer scan (``scan_step``) re-seeds Newton.

    Distinct converged solutions are reported, deepest first (if none penetrates, the closest
    one is reported as not in contact), re-ordered so that the tread-side contact (largest
    ``s1w``) comes first; the solutions are kept in ``tracked`` for the next sample.

    Parameters
    ----------
    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots, wheel_coef, \
rail_knots, rail_coef
        As in :func:`residual_jacobian_nb`.
    tracked : ndarray, shape (3, 4)
        Solutions of the previous sample, deepest first (in/out) [m, m, m, rad].
    n_tracked : int
        Valid rows of ``tracked`` [-].
    warm_start : bool
        False: ignore ``tracked`` (cold start from the scan and the probe every sample, the
        benchmark baseline).
    tolerance, max_iterations, jump_distance, distinct_distance, scan_step, probe_step, \
probe_gap, min_lateral_curvature
        See :class:`ContactSearchSettings`.
    out : ndarray, shape (MAX_CONTACTS, 18)
        Output records (see :func:`contact_frame_nb`); unused rows have ``valid = 0``.
    curvature : float
        Plan curvature of the rail in the side frame (see :func:`residual_jacobian_nb`) [1/m].
    probe : bool
        False skips step 2 (the tracked solutions are only followed; the scan still runs when
        they fail): the cheap update inside an outer iteration that moves the wheelset by
        micrometres, e.g. the rigid placement of ``contact.wear_pipeline``, which probes
        again at its converged pose [-].

    Returns
    -------
    n_tracked : int
        Rows of ``tracked`` now valid [-].
    n_newton : int
        Newton solves performed [-].
    """
    cand = np.empty((8, 4))
    cand_pen = np.empty(8)
    n_cand = 0
    n_newton = 0
    s = np.empty(4)
    beta0 = math.atan2(-rot[2, 0], rot[2, 2])
    need_scan = True
    if warm_start:
        for k in range(n_tracked):
            for i in range(4):
                s[i] = tracked[k, i]
            ok, delta, _ = newton_contact_nb(s, centre, rot, wheel_offset, rail_y, rail_z,
                                             inclination, wheel_knots, wheel_coef, rail_knots,
                                             rail_coef, tolerance, max_iterations, curvature)
            n_newton += 1
            if k == 0 and ok and abs(s[2] - tracked[k, 2]) <= jump_distance:
                need_scan = False
            if ok:
                n_cand = _add_candidate(cand, cand_pen, n_cand, s, -delta, distinct_distance)
    # Probe for contacts arising away from the known ones: vertical gap of the lowest circle
    # points every probe_step. Coarse pass every 4 stations; the stations between two coarse
    # ones are evaluated only where either coarse gap is below probe_gap + 0.5 mm (over 4
    # stations = 2 mm the gap cannot dip by more than ~0.04 mm: curvature differences stay
    # below 1/(13 mm)), so parts far from the rail cost a quarter.
    nw = wheel_knots.size
    w0 = wheel_knots[0]
    nst = int((wheel_knots[nw - 1] - w0) / probe_step) + 1
    ca = math.cos(inclination)
    sa = math.sin(inclination)
    sb0 = math.sin(beta0)
    cb0 = math.cos(beta0)
    gaps = np.full(nst, 1.0e9)
    for j in range(0, nst if probe else 0, 4):
        gaps[j], _, _ = _station_gap_sc_nb(centre, rot, wheel_offset, rail_y, rail_z, ca, sa,
                                           wheel_knots, wheel_coef, rail_knots, rail_coef,
                                           w0 + j * probe_step, sb0, cb0, curvature)
    refine = probe_gap + 5.0e-4
    for j in range(0, nst - 1 if probe else 0, 4):
        j1 = min(j + 4, nst - 1)
        if gaps[j] < refine or gaps[j1] < refine or j1 % 4 != 0:
            for i in range(j + 1, j1):
                gaps[i], _, _ = _station_gap_sc_nb(
                    centre, rot, wheel_offset, rail_y, rail_z, ca, sa, wheel_knots,
                    wheel_coef, rail_knots, rail_coef, w0 + i * probe_step, sb0, cb0,
                    curvature)
    if probe and (nst - 1) % 4 != 0:
        gaps[nst - 1], _, _ = _station_gap_sc_nb(
            centre, rot, wheel_offset, rail_y, rail_z, ca, sa, wheel_knots, wheel_coef,
            rail_knots, rail_coef, w0 + (nst - 1) * probe_step, sb0, cb0, curvature)
    for j in range(nst if probe else 0):
        left = gaps[j - 1] if j > 0 else 1.0e9
        right = gaps[j + 1] if j < nst - 1 else 1.0e9
        # A local minimum below the probe gap, away from the known solutions: seed Newton.
        if gaps[j] < probe_gap and gaps[j] <= left and gaps[j] <= right:
            w_j = w0 + j * probe_step
            near = False
            for c in range(n_cand):
                if abs(cand[c, 2] - w_j) < 1.5 * probe_step:
                    near = True
            if not near and n_newton < 8:
                _, s[0], s[1], s[3] = _station_gap_yawed_nb(
                    centre, rot, wheel_offset, rail_y, rail_z, inclination, wheel_knots,
                    wheel_coef, rail_knots, rail_coef, w_j, beta0, curvature)
                s[2] = w_j
                ok, delta, _ = newton_contact_nb(s, centre, rot, wheel_offset, rail_y,
                                                 rail_z, inclination, wheel_knots,
                                                 wheel_coef, rail_knots, rail_coef,
                                                 tolerance, max_iterations, curvature)
                n_newton += 1
                if ok:
                    n_cand = _add_candidate(cand, cand_pen, n_cand, s, -delta,
                                            distinct_distance)
    if need_scan or n_cand == 0:
        seeds = np.empty((3, 4))
        n_seeds = scan_seeds_nb(centre, rot, wheel_offset, rail_y, rail_z, inclination,
                                wheel_knots, wheel_coef, rail_knots, rail_coef, scan_step,
                                seeds, curvature)
        for k in range(n_seeds):
            for i in range(4):
                s[i] = seeds[k, i]
            ok, delta, _ = newton_contact_nb(s, centre, rot, wheel_offset, rail_y, rail_z,
                                             inclination, wheel_knots, wheel_coef, rail_knots,
                                             rail_coef, tolerance, max_iterations, curvature)
            n_newton += 1
            if ok:
                n_cand = _add_candidate(cand, cand_pen, n_cand, s, -delta, distinct_distance)
    # Order the candidates by penetration (deepest first): tracked for the next sample.
    order = np.argsort(-cand_pen[:n_cand])
    n_keep = min(n_cand, tracked.shape[0])
    for k in range(n_keep):
        for i in range(4):
            tracked[k, i] = cand[order[k], i]
    # Output: contacts with penetration (deepest two), else the closest non-contact.
    for k in range(out.shape[0]):
        out[k, 17] = 0.0
    n_out = 0
    for k in range(min(n_cand, out.shape[0])):
        j = order[k]
        if n_out > 0 and cand_pen[j] <= 0.0:
            break  # a second solution only when it is a real contact
        for i in range(4):
            s[i] = cand[j, i]
        contact_frame_nb(s, centre, rot, wheel_offset, rail_y, rail_z, inclination,
                         wheel_knots, wheel_coef, rail_knots, rail_coef,
                         min_lateral_curvature, out[n_out], curvature)
        n_out += 1
    # Tread-side contact first (largest s1w) so that rows keep their meaning over time.
    if n_out == 2 and out[1, 2] > out[0, 2]:
        for i in range(out.shape[1]):
            tmp = out[0, i]
            out[0, i] = out[1, i]
            out[1, i] = tmp
    return n_keep, n_newton


@njit(cache=True)
def _add_candidate(cand, cand_pen, n_cand, s, penetration, distinct_distance):
    for j in range(n_cand):
        if abs(cand[j, 2] - s[2]) < distinct_distance:
            return n_cand
    if n_cand >= cand.shape[0]:
        return n_cand
    for i in range(4):
        cand[n_cand, i] = s[i]
    cand_pen[n_cand] = penetration
    return n_cand + 1


@njit(cache=True)
def search_history_nb(poses, rails, wheel_offsets, inclinations, wheel_knots, wheel_coef,
                      rail_knots, rail_coef, warm_start, tolerance, max_iterations,
                      jump_distance, distinct_distance, scan_step, probe_step, probe_gap,
                      min_lateral_curvature, out):
    """Contact search over a time history of one wheelset, both wheels (thesis Fig. 6 loop).

    Parameters
    ----------
    poses : ndarray, shape (n, 6)
        Wheelset pose ``[x, y, z, yaw, roll, pitch]`` in the track frame [m, m, m, rad, rad,
        rad].
    rails : ndarray, shape (n, 2, 4)
        Rail state of each side in its side frame, columns :data:`RAIL_STATE`: profile origin
        ``(lateral, vertical)`` [m], roll of the rail head added to the inclination [rad] and
        plan curvature [1/m].
    wheel_offsets : ndarray, shape (2,)
        ``L`` of thesis Eq. 20 per side [m].
    inclinations : ndarray, shape (2,)
        Inward rail inclination per side, before the roll of ``rails`` [rad].
    wheel_knots, wheel_coef, rail_knots, rail_coef : tuple of two ndarray
        Left and right profile splines (see :class:`ProfileSpline`) [m].
    warm_start, tolerance, max_iterations, jump_distance, distinct_distance, scan_step, \
probe_step, probe_gap, min_lateral_curvature
        See :func:`wheel_contacts_nb`.
    out : ndarray, shape (n, 2, MAX_CONTACTS, 18)
        Output records in the side frame.

    Returns
    -------
    int
        Total Newton solves [-].
    """
    n = poses.shape[0]
    tracked = np.zeros((2, 3, 4))
    n_tracked = np.zeros(2, dtype=np.int64)
    centre = np.empty(3)
    total = 0
    for t in range(n):
        for side in range(2):
            sign = 1.0 if side == 0 else -1.0
            centre[0] = poses[t, 0]
            centre[1] = sign * poses[t, 1]
            centre[2] = poses[t, 2]
            rot = rotation_matrix_nb(sign * poses[t, 3], sign * poses[t, 4], poses[t, 5])
            n_tracked[side], n_newton = wheel_contacts_nb(
                centre, rot, wheel_offsets[side], rails[t, side, 0], rails[t, side, 1],
                inclinations[side] + rails[t, side, 2], wheel_knots[side], wheel_coef[side],
                rail_knots[side], rail_coef[side], tracked[side], n_tracked[side], warm_start,
                tolerance, max_iterations, jump_distance, distinct_distance, scan_step,
                probe_step, probe_gap, min_lateral_curvature, out[t, side], rails[t, side, 3])
            total += n_newton
    return total

# ---------------------------------------------------------------------------------------------
# Python-level helpers
# ---------------------------------------------------------------------------------------------


def side_pose(pose: np.ndarray, side: int) -> tuple[np.ndarray, np.ndarray]:
    """Wheelset centre and rotation (thesis Eq. 21) in the side frame of wheel ``side``.

    Parameters
    ----------
    pose : ndarray, shape (6,)
        ``[x, y, z, yaw, roll, pitch]`` in the track frame [m, m, m, rad, rad, rad].
    side : int
        0 left, 1 right (mirrored in y) [-].
    """
    sign = 1.0 if side == 0 else -1.0
    centre = np.array([pose[0], sign * pose[1], pose[2]])
    rot = rotation_matrix_nb(sign * pose[3], sign * pose[4], pose[5])
    return centre, rot


def _settings_tuple(settings: ContactSearchSettings):
    return (settings.tolerance, int(settings.max_iterations), settings.jump_distance,
            settings.distinct_distance, settings.scan_step, settings.probe_step,
            settings.probe_gap, settings.min_lateral_curvature)


def _rail_state(rail_offsets, n: int) -> np.ndarray:
    """Rail state ``(n, 2, 4)`` (:data:`RAIL_STATE`) from origins alone or a full state."""
    state = np.asarray(rail_offsets, dtype=float)
    if state.shape == (n, 2, 2):
        state = np.concatenate((state, np.zeros((n, 2, 2))), axis=2)
    if state.shape != (n, 2, len(RAIL_STATE)):
        raise InputError(f"rail offsets must have shape ({n}, 2, 2) or ({n}, 2, "
                         f"{len(RAIL_STATE)}), got {state.shape}", field="rail_offsets")
    return np.ascontiguousarray(state)


def search_wheelset_history(
    poses: np.ndarray,
    rail_offsets: np.ndarray,
    wheel: ProfileSpline,
    rail: ProfileSpline,
    track: TrackGeometry,
    settings: ContactSearchSettings | None = None,
    warm_start: bool = True,
    *,
    right: tuple | None = None,
) -> tuple[np.ndarray, int]:
    """Run the ECF-A search over a time history of one wheelset (both wheels).

    Parameters
    ----------
    poses : ndarray, shape (n, 6)
        ``[x, y, z, yaw, roll, pitch]`` relative to the track frame [m, m, m, rad, rad, rad].
    rail_offsets : ndarray, shape (n, 2, 4) or (n, 2, 2)
        Rail state per side in the side frame, columns :data:`RAIL_STATE` (profile origin
        lateral and vertical [m], rail roll [rad], plan curvature [1/m]), e.g. from
        :func:`bogie_cli.contact.wear_pipeline.rail_offsets`; with two columns, the origins
        only (no roll, straight rail).
    wheel, rail : ProfileSpline
        Profiles of the left side (of both sides unless ``right`` is given), side frame [m].
    track : TrackGeometry
        Placement of the left side (the rail origins come from ``rail_offsets``) [m].
    settings : ContactSearchSettings, optional
        Numerical settings.
    warm_start : bool
        Use the previous solution as the initial guess (thesis Fig. 6); False re-seeds every
        sample from the scan (slower; the benchmark baseline).
    right : tuple, optional
        ``(wheel, rail, track)`` of the right side, e.g. :attr:`ContactSetup.right`; default
        the left ones (symmetric wheelset and track).

    Returns
    -------
    records : ndarray, shape (n, 2, MAX_CONTACTS, 18)
        Contact records in the side frame (see :func:`contact_frame_nb`).
    newton_solves : int
        Newton solves performed [-].
    """
    settings = settings or ContactSearchSettings()
    wheel_r, rail_r, track_r = right if right is not None else (wheel, rail, track)
    poses = np.ascontiguousarray(poses, dtype=float)
    n = poses.shape[0]
    state = _rail_state(rail_offsets, n)
    out = np.zeros((n, 2, MAX_CONTACTS, RECORD))

    def pair(a, b):
        return (np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float))

    total = search_history_nb(
        poses, state, np.array([track.wheel_offset, track_r.wheel_offset]),
        np.array([track.rail_inclination, track_r.rail_inclination]),
        pair(wheel.knots, wheel_r.knots), pair(wheel.coefficients, wheel_r.coefficients),
        pair(rail.knots, rail_r.knots), pair(rail.coefficients, rail_r.coefficients),
        warm_start, *_settings_tuple(settings), out)
    return out, int(total)


def single_contacts(pose, wheel, rail, track, side=0, settings=None):
    """Contacts of one wheel at one pose at nominal rail position (cold start; for tests).

    Parameters
    ----------
    pose : array_like, shape (6,)
        ``[x, y, z, yaw, roll, pitch]`` [m, m, m, rad, rad, rad].
    wheel, rail : ProfileSpline
        Profiles of that side [m].
    track : TrackGeometry
        Nominal geometry of that side [m].
    side : int
        0 left, 1 right [-].
    settings : ContactSearchSettings, optional
        Numerical settings.

    Returns
    -------
    ndarray, shape (MAX_CONTACTS, 18)
        Records in the side frame (see :func:`contact_frame_nb`).
    """
    settings = settings or ContactSearchSettings()
    centre, rot = side_pose(np.asarray(pose, dtype=float), side)
    out = np.zeros((MAX_CONTACTS, RECORD))
    wheel_contacts_nb(centre, rot, track.wheel_offset, track.rail_lateral, track.rail_vertical,
                      track.rail_inclination, wheel.knots, wheel.coefficients, rail.knots,
                      rail.coefficients, np.zeros((3, 4)), 0, False,
                      *_settings_tuple(settings), out)
    return out


def max_penetration(pose, wheel, rail, track, side, settings=None) -> float:
    """Largest penetration of one wheel (negative: the smallest gap) [m].

    ``wheel``, ``rail`` and ``track`` are those of that side (see :func:`single_contacts`).
    """
    rec = single_contacts(pose, wheel, rail, track, side, settings)
    valid = rec[:, 17] > 0
    if not np.any(valid):
        raise ValueError("contact search found no solution")
    return float(np.max(rec[valid, 4]))


def rigid_contact_pose(lateral_displacement, yaw_angle, wheel, rail, track,
                       penetration=0.0, settings=None, iterations=30, initial=(0.0, 0.0), *,
                       right=None):
    """Vertical displacement and roll that give both wheels the same given penetration.

    Used to put a wheelset on the rails for geometric checks (e.g. the Manchester benchmark,
    where the vertical position follows from the load).

    Parameters
    ----------
    lateral_displacement : float
        Wheelset lateral displacement y [m].
    yaw_angle : float
        Yaw angle psi [rad].
    wheel, rail : ProfileSpline
        Profiles of the left side (of both unless ``right`` is given) [m].
    track : TrackGeometry
        Nominal geometry of the left side [m].
    penetration : float
        Target penetration on both wheels (0: rigid contact) [m].
    settings : ContactSearchSettings, optional
        Numerical settings.
    iterations : int
        Newton iterations [-].
    initial : tuple of float
        Starting ``(z, roll)``, e.g. the solution at a neighbouring lateral displacement
        (continuation; needed deep in flange contact) [m], [rad].
    right : tuple, optional
        ``(wheel, rail, track)`` of the right side (:attr:`ContactSetup.right`); default the
        left ones.

    Returns
    -------
    tuple of float
        ``(z, roll)`` [m], [rad].
    """
    sides = ((wheel, rail, track), right if right is not None else (wheel, rail, track))

    def errors(z, roll):
        pose = np.array([0.0, lateral_displacement, z, yaw_angle, roll, 0.0])
        return np.array([max_penetration(pose, *sides[side], side, settings)
                         for side in (0, 1)]) - penetration

    # Newton on (z, roll) with a finite-difference Jacobian: on a flange the penetration
    # changes with z by cos(contact angle) only, so a fixed-point iteration would not converge.
    x = np.array(initial, dtype=float)
    e = errors(*x)
    h = 1.0e-7
    for _ in range(iterations):
        jac = np.empty((2, 2))
        for j in range(2):
            xp = x.copy()
            xp[j] += h
            jac[:, j] = (errors(*xp) - e) / h
        step = np.linalg.solve(jac, -e)
        # Limit the step to 1 mm / 2 mrad so that a jump of the contact cannot throw it off,
        # and halve it while a wheel would lose every solution (lifted far off the rail).
        scale = min(1.0, 1.0e-3 / max(abs(step[0]), 1e-300), 2.0e-3 / max(abs(step[1]), 1e-300))
        for _ in range(20):
            try:
                e_new = errors(*(x + scale * step))
                break
            except ValueError:
                scale *= 0.5
        else:
            raise ValueError("no rigid contact position found")
        x = x + scale * step
        e = e_new
        if np.max(np.abs(e)) < 1.0e-11:
            break
    z, roll = float(x[0]), float(x[1])
    return z, roll


@dataclass(frozen=True)
class ContactSetup:
    """Splines and placement of both wheels of a wheelset, from :func:`contact_setup`.

    For a symmetric wheelset, iterating or indexing gives ``(wheel, rail, track)`` (what
    :func:`contact_setup` returned before it took right-side profiles), so that
    ``wheel, rail, track = contact_setup(...)`` and ``f(*setup)`` keep working. With
    different sides that raises TypeError (it would silently use the left side twice): use
    ``*setup.left`` and pass ``right=setup.right`` to the functions that treat both wheels.

    Attributes
    ----------
    wheel, rail : ProfileSpline
        Left wheel radius ``g(s1w)`` and placed left rail height ``f(s2r)`` [m].
    track : TrackGeometry
        Left placement [m].
    wheel_right, rail_right : ProfileSpline
        Right wheel radius and placed right rail height, in the right (mirrored) side frame;
        the left objects for a symmetric wheelset [m].
    track_right : TrackGeometry
        Right placement [m].
    """

    wheel: ProfileSpline
    rail: ProfileSpline
    track: TrackGeometry
    wheel_right: ProfileSpline
    rail_right: ProfileSpline
    track_right: TrackGeometry

    @property
    def left(self) -> tuple:
        """``(wheel, rail, track)`` of the left side."""
        return (self.wheel, self.rail, self.track)

    @property
    def right(self) -> tuple:
        """``(wheel, rail, track)`` of the right side."""
        return (self.wheel_right, self.rail_right, self.track_right)

    @property
    def symmetric(self) -> bool:
        """True when both sides share the same splines and placement."""
        return (self.wheel_right is self.wheel and self.rail_right is self.rail
                and self.track_right == self.track)

    @property
    def nominal_rolling_radius(self) -> float:
        """Mean of the two tape-circle radii (nominal spin ``V / r0``) [m]."""
        return 0.5 * (self.track.nominal_rolling_radius + self.track_right.nominal_rolling_radius)

    def _left_of_symmetric(self) -> tuple:
        # Unpacking a two-sided setup as one side would silently solve left/left: refuse it.
        if not self.symmetric:
            raise TypeError("this ContactSetup has different left and right sides: use "
                            "setup.left (and right=setup.right), not the setup itself")
        return self.left

    def __iter__(self):
        return iter(self._left_of_symmetric())

    def __len__(self) -> int:
        return 3

    def __getitem__(self, index):
        return self._left_of_symmetric()[index]


def deepest_contact(records: np.ndarray) -> np.ndarray:
    """The deepest valid contact of a record array.

    Parameters
    ----------
    records : ndarray, shape (k, RECORD)
        Records of :func:`single_contacts` (column 17 > 0 marks a solution, column 4 is the
        penetration [m]).

    Returns
    -------
    ndarray, shape (RECORD,)
        The valid row of largest penetration (the first of equal ones).

    Raises
    ------
    ValueError
        When no row is a solution.
    """
    valid = records[:, 17] > 0
    if not np.any(valid):
        raise ValueError("contact search found no solution")
    return records[np.argmax(np.where(valid, records[:, 4], -np.inf))]


def _touching_rail_vertical(wheel, rail, wheel_offset, rail_vertical, wheel_radius, settings):
    """Rail height at which the centred wheel at z = 0, zero roll just touches its rail."""
    for _ in range(50):
        track = TrackGeometry(wheel_offset, 0.0, rail_vertical, 0.0, wheel_radius)
        record = deepest_contact(single_contacts(np.zeros(6), wheel, rail, track, 0, settings))
        gap = -float(record[4])
        if abs(gap) < 1.0e-14:
            break
        # Newton: the normal penetration changes by cos(contact angle) per unit of rail height.
        # A plain fixed-point step (gap alone) shrinks the error only by 1 - cos(angle) per
        # step, which leaves a steep contact (a 70 deg cone) millimetres off after a few steps.
        rail_vertical += gap / max(math.cos(float(record[13])), 0.05)
    else:
        raise ValueError("rail placement did not converge: no touching rail height found")
    return rail_vertical


def _with_contact_point(track: TrackGeometry, record: np.ndarray) -> TrackGeometry:
    return TrackGeometry(track.wheel_offset, track.rail_lateral, track.rail_vertical,
                         track.rail_inclination, track.nominal_rolling_radius,
                         float(record[6]), float(record[7]))


def contact_setup(wheel_profile, rail_profile, gauge: float = 1.435,
                  back_to_back: float = 1.360, wheel_radius: float = 0.460,
                  inclination: float = 0.0, gauge_depth: float = 0.014,
                  sample_step: float = 1.0e-4,
                  settings: ContactSearchSettings | None = None, *,
                  wheel_right=None, rail_right=None,
                  wheel_radius_right: float | None = None) -> ContactSetup:
    """Splines and placement for the search from :class:`bogie_cli.contact.profiles.Profile`.

    The rails are placed with :func:`bogie_cli.contact.geometry.place_rail` (inclination
    applied, gauge point at ``gauge/2`` from the track centre, top at height 0), so the search
    and the 2-D contact table share the same placement. The fitted ranges of the profiles are
    resampled every ``sample_step`` and interpolated by cubic splines evaluated in numba.

    Vertical placement: both rail tops lie at one height (that of the 2-D table), chosen so
    that the centred, unyawed wheelset in rigid contact sits at z = 0. For identical sides the
    rigid roll there is zero and this is the height at which the centred wheelset at q = 0
    just touches both rails (the construction used before right-side profiles existed, kept
    bit for bit); for different sides the centred wheelset touches with the rigid roll of
    :func:`rigid_contact_pose`, which the 2-D table also gives. Each side's
    :class:`TrackGeometry` records the rail point touched there (the pivot of the rail roll
    from cross level, :func:`bogie_cli.contact.wear_pipeline.rail_offsets`).

    Parameters
    ----------
    wheel_profile : Profile
        Left wheel profile (``kind="wheel"``, radius excess rho(s), s outward from the tape
        circle).
    rail_profile : Profile
        Left rail profile (``kind="rail"``, height up, q outward).
    gauge : float
        Track gauge between the gauge points [m].
    back_to_back : float
        Flange-back distance of the wheelset [m].
    wheel_radius : float
        Tape-circle radius r0 of the left wheel (and of the right one by default) [m].
    inclination : float
        Rail inclination angle, ``atan(1/40)`` for 1:40, 0 for a canted file [rad].
    gauge_depth : float
        Depth of the gauge point below the rail top [m].
    sample_step : float
        Resampling step of the profile splines [m].
    settings : ContactSearchSettings, optional
        Numerical settings for the vertical placement.
    wheel_right, rail_right : Profile, optional
        Right wheel and rail profiles, in the same profile conventions as the left ones
        (mirrored by the side frame); default the left ones.
    wheel_radius_right : float, optional
        Tape-circle radius of the right wheel; default ``wheel_radius`` [m].

    Returns
    -------
    ContactSetup
        Both sides' splines and placement; unpacks as the left ``(wheel, rail, track)``.
    """
    from bogie_cli.contact.geometry import place_rail

    def side(wheel_p, rail_p, radius):
        placed = place_rail(rail_p, gauge, inclination, gauge_depth)
        w_lat, w_h = wheel_p.sample(sample_step)
        r_lat, r_h = placed.sample(sample_step)
        wheel = ProfileSpline.from_points(w_lat, radius + w_h, name=wheel_p.name)
        rail = ProfileSpline.from_points(r_lat, r_h, name=rail_p.name)
        return wheel, rail, 0.5 * back_to_back + wheel_p.flange_back_offset

    radius_right = wheel_radius if wheel_radius_right is None else float(wheel_radius_right)
    wheel, rail, wheel_offset = side(wheel_profile, rail_profile, wheel_radius)
    rail_vertical = _touching_rail_vertical(wheel, rail, wheel_offset, -wheel_radius,
                                            wheel_radius, settings)
    track = TrackGeometry(wheel_offset, 0.0, rail_vertical, 0.0, wheel_radius)
    if wheel_right is None and rail_right is None and radius_right == wheel_radius:
        right = None
    else:
        right = side(wheel_right if wheel_right is not None else wheel_profile,
                     rail_right if rail_right is not None else rail_profile, radius_right)
        same = (np.array_equal(right[0].knots, wheel.knots)
                and np.array_equal(right[0].coefficients, wheel.coefficients)
                and np.array_equal(right[1].knots, rail.knots)
                and np.array_equal(right[1].coefficients, rail.coefficients)
                and right[2] == wheel_offset and radius_right == wheel_radius)
        right = None if same else right
    if right is None:
        # Identical sides: the centred wheelset at q = 0 touches both rails.
        point = deepest_contact(single_contacts(np.zeros(6), wheel, rail, track, 0, settings))
        track = _with_contact_point(track, point)
        return ContactSetup(wheel, rail, track, wheel, rail, track)
    wheel_r, rail_r, offset_r = right
    track_r = TrackGeometry(offset_r, 0.0, rail_vertical, 0.0, radius_right)
    z, roll = rigid_contact_pose(0.0, 0.0, wheel, rail, track, settings=settings,
                                 right=(wheel_r, rail_r, track_r))
    # Moving both rails by -z puts the rigid wheelset at z = 0 (translation, exact).
    track = TrackGeometry(wheel_offset, 0.0, rail_vertical - z, 0.0, wheel_radius)
    track_r = TrackGeometry(offset_r, 0.0, rail_vertical - z, 0.0, radius_right)
    pose = np.array([0.0, 0.0, 0.0, 0.0, roll, 0.0])
    track = _with_contact_point(track, deepest_contact(
        single_contacts(pose, wheel, rail, track, 0, settings)))
    track_r = _with_contact_point(track_r, deepest_contact(
        single_contacts(pose, wheel_r, rail_r, track_r, 1, settings)))
    return ContactSetup(wheel, rail, track, wheel_r, rail_r, track_r)
