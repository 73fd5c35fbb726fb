"""Semi-active (MR) damper models as compiled functions of plain floats and arrays.

Every model is described by an integer code, a parameter row ``params`` (float array, columns
below) and an internal state row ``states`` (float array of length :data:`N_DAMPER_STATES`, of
which the model uses the first ``DAMPER_STATE_COUNT[code]``), so an engine can store the
parameters as a column block of its element array and the states in its state vector.

Sign conventions (all models)
-----------------------------
``stroke`` x = x_upper - x_lower is the extension of the damper [m] (for a primary damper: bogie
frame point minus axle box point), ``stroke_rate`` v = dx/dt [m/s]. The returned force F [N] is
positive in tension: the damper pulls the upper body by -F and the lower by +F, so the power
absorbed by the damper is F v [W] (positive when it dissipates). ``command`` is the normalised
command in [0, 1]: 0 is the off state (zero current/voltage), 1 the on state (the maximum
voltage ``BW_V_MAX`` of the Bouc-Wen model, or ``c_on`` / ``f_y,on``).

Models
------
* ``D_LINEAR`` (0): F = c v, ``params[0] = c`` [N s/m]; no states. The passive reference.
* ``D_BOUC_WEN`` (1): modified Bouc-Wen model, Spencer, Dyke, Sain & Carlson, J. Eng. Mech.
  123(3):230-238 (1997), equations as in REFERENCES 5.1 (marked unconfirmed there, so every
  parameter is an input)::

      F  = c1 y' + k1 (x - x0)
      z' = -gamma |x' - y'| z |z|^(n-1) - beta (x' - y') |z|^n + A (x' - y')
      y' = [alpha z + c0 x' + k0 (x - y)] / (c0 + c1)
      alpha = alpha_a + alpha_b u,  c1 = c1a + c1b u,  c0 = c0a + c0b u
      u' = -eta (u - v_cmd),  v_cmd = command * v_max

  States: y [m], z [m], u [V].
* ``D_BINGHAM`` (2): F = c(u) v + f_y(u) tanh(v / v0), c and f_y linear in the filtered command
  u in [0, 1], u' = -eta (u - command) (REFERENCES 5.2, the tanh replaces sign(v) so that the
  force is continuous; v0 is the smoothing velocity). State: u [1].
* ``D_TWO_STATE`` (3): F = [c_off + (c_on - c_off) u] v with u' = (command - u) / tau, the
  two-state viscous model with a switching time constant (REFERENCES 5.2). State: u [1].

Integration
-----------
:func:`damper_derivative` gives the state derivatives for an explicit integrator that carries
the states with the body DOFs. The Bouc-Wen evolutionary variable z is stiff (gamma, beta ~ 1e6
m^-2: near saturation its relaxation rate is n (gamma + |beta|) |x' - y'| |z|^(n-1), about 2e4
1/s at 0.2 m/s), so plain RK4 at an engine step of 0.5-5 ms is unstable. :func:`damper_advance`
advances the states over one engine step h along a stroke given at both ends of the step
(cubic Hermite in between; the end may be a prediction x + h v + h^2 a / 2), in RK4 sub-steps
whose count comes from that rate bound (lambda h_sub <= 2; RK4 is stable to 2.78), with the
command lag solved exactly; it also returns the mid-step states. Inside the engine's RK4 stages
:func:`damper_stage_force` advances the step-start states in the same way to the stage's time
(0, h/2, h/2, h) along the Hermite stroke from the step start to the stage's own stroke and
rate, and evaluates the force of those states, so each stage's force is a function of that
stage's state (the scheme of an integrator that carries the states with the bodies, without
RK4's stability limit on the stiff z). The first-order correction of the held step-start
states (:func:`damper_force_corrected`, dz = dz/dx (x - x_start), which the stages used before)
leaves out the relaxation of z through y' within the step, rate A alpha/(c0 + c1) = 1.6e3 1/s
for the railway vertical set at the on state (lambda h = 1.6 at 1 ms), and is first order in
h: passive-on in z on model B in R 150 m gave a damper force rms 1.5 % and N_MV 2.2 % low at
1 ms (0.8 % and 1.2 % at 0.5 ms) against the converged value, where :func:`damper_stage_force`
is within 0.07 % and 0.05 % at 1 ms. It remains for single evaluations outside an integrator
(a Jacobian). The viscous part c0 c1/(c0 + c1) v of the force responds to the stroke rate at
once, as in the continuous model; the pre-yield stiffness alpha A c1/(c0 + c1)
(:func:`bouc_wen_preyield_stiffness`) is a physical spring that the step must resolve.

The compiled functions that the engine calls inside its time loop take arrays owned by their
caller, never allocate and never return an array, so they are compiled with ``_nrt=False``, as
the engine's right-hand side is (:mod:`bogie_cli.engine.kernels`, "Reference counts"): with
reference counting each call paid an atomic increment and decrement per array argument, and
eight dampers make about a hundred such calls per step. The arithmetic is unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Model codes.
D_LINEAR, D_BOUC_WEN, D_BINGHAM, D_TWO_STATE = 0, 1, 2, 3
N_DAMPER_MODELS = 4
N_DAMPER_STATES = 3  # the largest state count (Bouc-Wen: y, z, u)
N_DAMPER_PARAMS = 16  # width of a parameter row (the Bouc-Wen row is the widest)
DAMPER_STATE_COUNT = np.array([0, 3, 1, 1], dtype=np.int64)
DAMPER_NAMES = ("linear", "bouc_wen", "bingham", "two_state")

# D_LINEAR parameter column.
LIN_C = 0

# D_BOUC_WEN parameter columns (SI: N, m, s, V).
BW_C0A, BW_C0B, BW_K0, BW_C1A, BW_C1B, BW_K1, BW_X0 = 0, 1, 2, 3, 4, 5, 6
BW_ALPHA_A, BW_ALPHA_B, BW_GAMMA, BW_BETA, BW_A, BW_N, BW_ETA = 7, 8, 9, 10, 11, 12, 13
BW_V_MAX = 14  # voltage of the on state [V]
BW_Y, BW_Z, BW_U = 0, 1, 2  # state columns

# D_BINGHAM parameter columns.
BI_C_OFF, BI_C_ON, BI_FY_OFF, BI_FY_ON, BI_V0, BI_ETA = 0, 1, 2, 3, 4, 5

# D_TWO_STATE parameter columns.
TS_C_OFF, TS_C_ON, TS_TAU = 0, 1, 2

# Lag-only models share the state column of the filtered command.
LAG_U = 0

# The sub-step count is capped so that a pathological state cannot stall a run.
MAX_SUBSTEPS = 4000
# lambda h_sub per sub-step; RK4 is stable up to 2.78 on the negative real axis
SUBSTEP_RATE_LIMIT = 2.0


def spencer_1997_parameters(v_max: float = 2.25) -> np.ndarray:
    """Modified Bouc-Wen parameters of REFERENCES 5.1 (Spencer et al. 1997, Table 1, [U]) in SI.

    Parameters
    ----------
    v_max : float
        Voltage of the on state (command 1) [V].

    Returns
    -------
    numpy.ndarray
        Parameter row of length :data:`N_DAMPER_PARAMS` for ``D_BOUC_WEN``.
    """
    p = np.zeros(N_DAMPER_PARAMS)
    p[BW_C0A], p[BW_C0B], p[BW_K0] = 2100.0, 350.0, 4690.0
    p[BW_C1A], p[BW_C1B], p[BW_K1], p[BW_X0] = 28300.0, 295.0, 500.0, 0.143
    p[BW_ALPHA_A], p[BW_ALPHA_B] = 14000.0, 69500.0
    p[BW_GAMMA], p[BW_BETA], p[BW_A], p[BW_N] = 3.63e6, 3.63e6, 301.0, 2.0
    p[BW_ETA], p[BW_V_MAX] = 190.0, v_max
    return p


@njit(cache=True, _nrt=False)
def _bw_coefficients(p, u):
    alpha = p[BW_ALPHA_A] + p[BW_ALPHA_B] * u
    c0 = p[BW_C0A] + p[BW_C0B] * u
    c1 = p[BW_C1A] + p[BW_C1B] * u
    return alpha, c0, c1


@njit(cache=True, _nrt=False)
def _bw_ydot(p, y, z, u, x, v):
    alpha, c0, c1 = _bw_coefficients(p, u)
    return (alpha * z + c0 * v + p[BW_K0] * (x - y)) / (c0 + c1)


@njit(cache=True, _nrt=False)
def _bw_zdot(p, z, w):
    n = p[BW_N]
    az = abs(z)
    # |z|^(n-1) z and |z|^n written so that n = 1 and n = 2 cost no pow call
    if n == 2.0:
        zn1 = az
        zn = az * az
    elif n == 1.0:
        zn1 = 1.0
        zn = az
    else:
        zn1 = az ** (n - 1.0)
        zn = zn1 * az
    return -p[BW_GAMMA] * abs(w) * z * zn1 - p[BW_BETA] * w * zn + p[BW_A] * w


@njit(cache=True, _nrt=False)
def damper_force(model, params, states, stroke, stroke_rate):
    """Damper force from the internal states and the current stroke.

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row of the model (columns in the module docstring).
    states : numpy.ndarray
        Internal states of the model [m, m, V] (Bouc-Wen) or [1] (lag models).
    stroke : float
        Extension x_upper - x_lower [m].
    stroke_rate : float
        Extension rate [m/s].

    Returns
    -------
    float
        Force, positive in tension [N]; F * stroke_rate is the absorbed power [W].
    """
    if model == D_LINEAR:
        return params[LIN_C] * stroke_rate
    if model == D_BOUC_WEN:
        y, z, u = states[BW_Y], states[BW_Z], states[BW_U]
        c1 = params[BW_C1A] + params[BW_C1B] * u
        return c1 * _bw_ydot(params, y, z, u, stroke, stroke_rate) + params[BW_K1] * (
            stroke - params[BW_X0])
    u = states[LAG_U]
    if model == D_BINGHAM:
        c = params[BI_C_OFF] + (params[BI_C_ON] - params[BI_C_OFF]) * u
        fy = params[BI_FY_OFF] + (params[BI_FY_ON] - params[BI_FY_OFF]) * u
        return c * stroke_rate + fy * math.tanh(stroke_rate / params[BI_V0])
    # D_TWO_STATE
    return (params[TS_C_OFF] + (params[TS_C_ON] - params[TS_C_OFF]) * u) * stroke_rate


@njit(cache=True, _nrt=False)
def damper_force_corrected(model, params, states, stroke, stroke_rate, stroke_error):
    """Damper force with the states corrected to first order for a stroke error.

    The states handed to a stage were advanced along a predicted stroke; when the stage's
    actual stroke differs by ``stroke_error`` = actual - predicted, the Bouc-Wen evolutionary
    variable differs by dz/dx stroke_error, dz/dx = A - (gamma sgn(w z) + beta) |z|^n (the
    pre-yield slope A is large, so this term carries the model's stiffness alpha A c1/(c0+c1)
    into the stage, which keeps the coupling with a light body stable). The lag models have no
    stroke-dependent state and give :func:`damper_force`.

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    states : numpy.ndarray
        Internal states at the stage time along the predicted stroke.
    stroke : float
        Actual extension at the stage [m].
    stroke_rate : float
        Actual extension rate at the stage [m/s].
    stroke_error : float
        Actual minus predicted extension at the stage [m].

    Returns
    -------
    float
        Force, positive in tension [N].
    """
    if model != D_BOUC_WEN or stroke_error == 0.0:
        return damper_force(model, params, states, stroke, stroke_rate)
    y, z, u = states[BW_Y], states[BW_Z], states[BW_U]
    alpha, c0, c1 = _bw_coefficients(params, u)
    w = stroke_rate - _bw_ydot(params, y, z, u, stroke, stroke_rate)
    # the branch of the current motion: loading (w z >= 0) or unloading
    sgn = 1.0 if w * z >= 0.0 else -1.0
    az = abs(z)
    zn = az * az if params[BW_N] == 2.0 else az ** params[BW_N]
    dzdx = params[BW_A] - (params[BW_GAMMA] * sgn + params[BW_BETA]) * zn
    zc = z + dzdx * stroke_error
    ydot = (alpha * zc + c0 * stroke_rate + params[BW_K0] * (stroke - y)) / (c0 + c1)
    return c1 * ydot + params[BW_K1] * (stroke - params[BW_X0])


def bouc_wen_preyield_stiffness(params: np.ndarray, command: float) -> float:
    """Pre-yield stiffness alpha A c1 / (c0 + c1) of the Bouc-Wen model at a command [N/m].

    Below yield z' = A w, so the hysteretic element acts as this spring on the structure; an
    explicit engine step must resolve it like any other spring (it is 4.7e7 N/m for the
    Spencer set at 2.25 V, 30 times the primary vertical spring after railway scaling).

    Parameters
    ----------
    params : numpy.ndarray
        Bouc-Wen parameter row.
    command : float
        Normalised command [1].
    """
    u = command * params[BW_V_MAX]
    alpha = params[BW_ALPHA_A] + params[BW_ALPHA_B] * u
    c0 = params[BW_C0A] + params[BW_C0B] * u
    c1 = params[BW_C1A] + params[BW_C1B] * u
    return float(alpha * params[BW_A] * c1 / (c0 + c1))


@njit(cache=True, _nrt=False)
def damper_derivative(model, params, states, stroke, stroke_rate, command, out):
    """Time derivatives of the internal states (for an explicit integrator).

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    states : numpy.ndarray
        Internal states.
    stroke : float
        Extension [m].
    stroke_rate : float
        Extension rate [m/s].
    command : float
        Normalised command in [0, 1] [1].
    out : numpy.ndarray
        Receives the derivatives ([m/s, m/s, V/s] or [1/s]); length :data:`N_DAMPER_STATES`.
    """
    for i in range(out.shape[0]):
        out[i] = 0.0
    if model == D_BOUC_WEN:
        y, z, u = states[BW_Y], states[BW_Z], states[BW_U]
        yd = _bw_ydot(params, y, z, u, stroke, stroke_rate)
        out[BW_Y] = yd
        out[BW_Z] = _bw_zdot(params, z, stroke_rate - yd)
        out[BW_U] = -params[BW_ETA] * (u - command * params[BW_V_MAX])
    elif model == D_BINGHAM:
        out[LAG_U] = -params[BI_ETA] * (states[LAG_U] - command)
    elif model == D_TWO_STATE:
        out[LAG_U] = (command - states[LAG_U]) / params[TS_TAU]


@njit(cache=True, _nrt=False)
def _hermite(x0, v0, x1, v1, h, t):
    # cubic Hermite stroke and its derivative between the two ends of an engine step
    s = t / h
    s2 = s * s
    s3 = s2 * s
    x = ((2.0 * s3 - 3.0 * s2 + 1.0) * x0 + (s3 - 2.0 * s2 + s) * h * v0
         + (-2.0 * s3 + 3.0 * s2) * x1 + (s3 - s2) * h * v1)
    v = ((6.0 * s2 - 6.0 * s) * x0 / h + (3.0 * s2 - 4.0 * s + 1.0) * v0
         + (-6.0 * s2 + 6.0 * s) * x1 / h + (3.0 * s2 - 2.0 * s) * v1)
    return x, v


@njit(cache=True, _nrt=False)
def bouc_wen_substeps(params, states, stroke_rate_start, stroke_rate_end, h):
    """Number of RK4 sub-steps that keeps the stiff Bouc-Wen states stable over a step h.

    The rate bound is n (gamma + |beta|) |w| z_max^(n-1) + A alpha/(c0 + c1) + k0/(c0 + c1),
    with z_max = (A / (gamma + beta))^(1/n) the saturation of z and |w| bounded by the larger
    stroke rate plus |y'| at the start; the count makes lambda h_sub <= SUBSTEP_RATE_LIMIT (2).

    Parameters
    ----------
    params : numpy.ndarray
        Bouc-Wen parameter row.
    states : numpy.ndarray
        States at the start of the step.
    stroke_rate_start, stroke_rate_end : float
        Stroke rate at the two ends of the step [m/s].
    h : float
        Engine step [s].

    Returns
    -------
    int
        Sub-step count, at least 1 and at most :data:`MAX_SUBSTEPS`.
    """
    u = max(states[BW_U], params[BW_V_MAX])
    alpha, c0, c1 = _bw_coefficients(params, u)
    n = params[BW_N]
    gb = params[BW_GAMMA] + abs(params[BW_BETA])
    ratio = params[BW_A] / max(params[BW_GAMMA] + params[BW_BETA], 1e-300)
    # (n = 2, the usual exponent, without pow calls: this runs at every RK4 stage)
    zsat = math.sqrt(ratio) if n == 2.0 else ratio ** (1.0 / n)
    zmax = max(zsat, abs(states[BW_Z]))
    yd = abs(_bw_ydot(params, states[BW_Y], states[BW_Z], states[BW_U], 0.0, stroke_rate_start))
    w = max(abs(stroke_rate_start), abs(stroke_rate_end)) + yd
    zn1 = zmax if n == 2.0 else zmax ** (n - 1.0)
    lam = n * gb * w * zn1 + (params[BW_A] * alpha + params[BW_K0]) / (c0 + c1)
    m = int(math.ceil(h * lam / SUBSTEP_RATE_LIMIT))
    if m < 1:
        m = 1
    if m > MAX_SUBSTEPS:
        m = MAX_SUBSTEPS
    return m


@njit(cache=True, _nrt=False)
def _bw_yz(p, y, z, u, x, v):
    yd = _bw_ydot(p, y, z, u, x, v)
    return yd, _bw_zdot(p, z, v - yd)


@njit(cache=True, _nrt=False)
def _bouc_wen_advance(p, s, x0, v0, x1, v1, command, h, mid):
    m = bouc_wen_substeps(p, s, v0, v1, h)
    m += m % 2  # even, so that the mid-step states fall on a sub-step boundary
    _bouc_wen_substep(p, s, x0, v0, x1, v1, command, h, m, mid)


@njit(cache=True, _nrt=False)
def _bw_yz_fast(p, y, z, x, v, alpha, c0, k0, inv_c, n2, zn_pow):
    # _bw_yz with the coefficients of one command value precomputed (inv_c = 1/(c0 + c1))
    yd = (alpha * z + c0 * v + k0 * (x - y)) * inv_c
    w = v - yd
    az = abs(z)
    if n2:
        zn1 = az
        zn = az * az
    else:
        zn1 = az ** (zn_pow - 1.0)
        zn = zn1 * az
    return yd, -p[BW_GAMMA] * abs(w) * z * zn1 - p[BW_BETA] * w * zn + p[BW_A] * w


@njit(cache=True, _nrt=False)
def _bouc_wen_substep(p, s, x0, v0, x1, v1, command, h, m, mid):
    # m RK4 sub-steps along the Hermite stroke; the states after m/2 of them into mid
    hs = h / m
    target = command * p[BW_V_MAX]
    decay = math.exp(-p[BW_ETA] * hs)
    half_decay = math.sqrt(decay)
    # the cubic Hermite stroke in power form x0 + v0 t + b t^2 + c t^3 (Horner in the loop)
    slope = (x1 - x0) / h
    b = (3.0 * slope - 2.0 * v0 - v1) / h
    c = (v0 + v1 - 2.0 * slope) / (h * h)
    k0 = p[BW_K0]
    n = p[BW_N]
    n2 = n == 2.0
    y, z, u = s[BW_Y], s[BW_Z], s[BW_U]
    xa, va = x0, v0
    # a sub-step's end coefficients are the next one's start (the same u): computed once
    a1, e1, f1 = _bw_coefficients(p, u)
    i1 = 1.0 / (e1 + f1)
    for k in range(m):
        if 2 * k == m:
            mid[BW_Y], mid[BW_Z], mid[BW_U] = y, z, u
        tb = (k + 0.5) * hs
        tc = (k + 1.0) * hs
        xb = x0 + tb * (v0 + tb * (b + tb * c))
        vb = v0 + tb * (2.0 * b + 3.0 * c * tb)
        xc = x0 + tc * (v0 + tc * (b + tc * c))
        vc = v0 + tc * (2.0 * b + 3.0 * c * tc)
        # the command lag is linear: solve it exactly and use its midpoint value in the stage
        u_end = target + (u - target) * decay
        u_mid = target + (u - target) * half_decay
        a2, e2, f2 = _bw_coefficients(p, u_mid)
        a4, e4, f4 = _bw_coefficients(p, u_end)
        i2 = 1.0 / (e2 + f2)
        i4 = 1.0 / (e4 + f4)
        ky1, kz1 = _bw_yz_fast(p, y, z, xa, va, a1, e1, k0, i1, n2, n)
        ky2, kz2 = _bw_yz_fast(p, y + 0.5 * hs * ky1, z + 0.5 * hs * kz1, xb, vb, a2, e2, k0,
                               i2, n2, n)
        ky3, kz3 = _bw_yz_fast(p, y + 0.5 * hs * ky2, z + 0.5 * hs * kz2, xb, vb, a2, e2, k0,
                               i2, n2, n)
        ky4, kz4 = _bw_yz_fast(p, y + hs * ky3, z + hs * kz3, xc, vc, a4, e4, k0, i4, n2, n)
        y += hs / 6.0 * (ky1 + 2.0 * ky2 + 2.0 * ky3 + ky4)
        z += hs / 6.0 * (kz1 + 2.0 * kz2 + 2.0 * kz3 + kz4)
        u = u_end
        xa, va = xc, vc
        a1, e1, f1, i1 = a4, e4, f4, i4
    s[BW_Y], s[BW_Z], s[BW_U] = y, z, u


@njit(cache=True, _nrt=False)
def damper_stage_force(model, params, states, stroke_start, rate_start, stroke, stroke_rate,
                       command, tau, scratch):
    """Damper force at an RK4 stage from the states advanced to the stage time along its stroke.

    The internal states are advanced from their values at the step start over ``tau`` (the
    stage time minus the step start) along the cubic Hermite stroke from the step start's
    (stroke, rate) to the stage's own, with the same sub-stepping as :func:`damper_advance`
    (the command lag exactly), and the force is :func:`damper_force` of those states: each
    stage's force is a function of that stage's state, as when the states are integrated with
    the bodies, but stable for the stiff Bouc-Wen states. (The first-order stroke correction of
    :func:`damper_force_corrected` leaves out the relaxation of z through y' within the step
    and lets z run past its saturation: first order in h, see the module docstring and
    :mod:`bogie_cli.control`.)

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    states : numpy.ndarray
        Internal states at the step start (not modified).
    stroke_start, rate_start : float
        Extension [m] and its rate [m/s] at the step start.
    stroke, stroke_rate : float
        Extension [m] and its rate [m/s] at the stage.
    command : float
        Normalised command held over the step [1].
    tau : float
        Stage time minus step start [s]; 0 gives :func:`damper_force` of ``states``.
    scratch : numpy.ndarray
        Work array of at least ``2 N_DAMPER_STATES`` (overwritten).

    Returns
    -------
    float
        Force, positive in tension [N].
    """
    if tau <= 0.0 or model == D_LINEAR:
        return damper_force(model, params, states, stroke, stroke_rate)
    st = scratch[0:N_DAMPER_STATES]
    for i in range(N_DAMPER_STATES):
        st[i] = states[i]
    if model == D_BOUC_WEN:
        m = bouc_wen_substeps(params, st, rate_start, stroke_rate, tau)
        _bouc_wen_substep(params, st, stroke_start, rate_start, stroke, stroke_rate, command,
                          tau, m, scratch[N_DAMPER_STATES:2 * N_DAMPER_STATES])
    elif model == D_BINGHAM:
        st[LAG_U] = command + (st[LAG_U] - command) * math.exp(-params[BI_ETA] * tau)
    else:
        st[LAG_U] = command + (st[LAG_U] - command) * math.exp(-tau / params[TS_TAU])
    return damper_force(model, params, st, stroke, stroke_rate)


@njit(cache=True, _nrt=False)
def damper_advance(model, params, states, stroke_start, rate_start, stroke_end, rate_end,
                   command, h, mid):
    """Advance the internal states in place over one engine step (stable at h = 0.5-5 ms).

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    states : numpy.ndarray
        Internal states, updated in place.
    stroke_start, rate_start : float
        Extension [m] and its rate [m/s] at the start of the step.
    stroke_end, rate_end : float
        The same at the end of the step [m], [m/s] (a prediction is enough, see
        :mod:`bogie_cli.control` for the scheme).
    command : float
        Normalised command in [0, 1], held over the step [1].
    h : float
        Step [s].
    mid : numpy.ndarray
        Receives the states at mid-step (for the RK4 midpoint stages).
    """
    if model == D_BOUC_WEN:
        _bouc_wen_advance(params, states, stroke_start, rate_start, stroke_end, rate_end,
                          command, h, mid)
    elif model == D_BINGHAM:
        decay = math.exp(-0.5 * params[BI_ETA] * h)
        mid[LAG_U] = command + (states[LAG_U] - command) * decay
        states[LAG_U] = command + (mid[LAG_U] - command) * decay
    elif model == D_TWO_STATE:
        decay = math.exp(-0.5 * h / params[TS_TAU])
        mid[LAG_U] = command + (states[LAG_U] - command) * decay
        states[LAG_U] = command + (mid[LAG_U] - command) * decay


@njit(cache=True, _nrt=False)
def damper_initial_states(model, params, command, out):
    """Internal states at rest with a steady command (stroke and its rate zero).

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    command : float
        Steady normalised command [1].
    out : numpy.ndarray
        Receives the states.
    """
    for i in range(out.shape[0]):
        out[i] = 0.0
    if model == D_BOUC_WEN:
        out[BW_U] = command * params[BW_V_MAX]
    elif model == D_BINGHAM or model == D_TWO_STATE:
        out[LAG_U] = command


@njit(cache=True)
def sinusoid_response(model, params, amplitude, frequency, command, h, cycles, out):
    """Force of a damper driven by a sinusoidal stroke x = X sin(2 pi f t) at a steady command.

    The states start at rest with the command already applied; ``out`` (n, 3) receives time
    [s], stroke [m] and force [N] at t = k h, k = 0..n-1 (n = cycles / (f h)), from
    :func:`damper_advance` at step h.

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    amplitude : float
        X [m].
    frequency : float
        f [Hz].
    command : float
        Normalised command [1].
    h : float
        Step [s].
    cycles : float
        Number of periods to run [1].
    out : numpy.ndarray
        (n, 3) output rows.
    """
    states = np.zeros(N_DAMPER_STATES)
    mid = np.zeros(N_DAMPER_STATES)
    damper_initial_states(model, params, command, states)
    w = 2.0 * math.pi * frequency
    for k in range(out.shape[0]):
        t = k * h
        x0 = amplitude * math.sin(w * t)
        v0 = amplitude * w * math.cos(w * t)
        x1 = amplitude * math.sin(w * (t + h))
        v1 = amplitude * w * math.cos(w * (t + h))
        out[k, 0] = t
        out[k, 1] = x0
        out[k, 2] = damper_force(model, params, states, x0, v0)
        damper_advance(model, params, states, x0, v0, x1, v1, command, h, mid)


def equivalent_damping(model: int, params: np.ndarray, amplitude: float, frequency: float,
                       command: float, step: float = 1e-4, cycles: int = 20) -> float:
    """Equivalent viscous damping E / (pi w X^2) of the last full cycle of a sinusoidal stroke.

    Parameters
    ----------
    model : int
        Model code ``D_*``.
    params : numpy.ndarray
        Parameter row.
    amplitude : float
        Stroke amplitude X [m].
    frequency : float
        f [Hz].
    command : float
        Steady normalised command [1].
    step : float
        Step [s]; an integer number of steps per period is used.
    cycles : int
        Periods run before the measured one (the Bouc-Wen internal displacement y relaxes with
        k0/(c0 + c1), about 0.15 1/s for the Spencer set) [1].

    Returns
    -------
    float
        Equivalent damping [N s/m].
    """
    per = max(int(round(1.0 / (frequency * step))), 8)
    h = 1.0 / (frequency * per)
    out = np.zeros(((cycles + 1) * per + 1, 3))
    sinusoid_response(model, np.asarray(params, dtype=float), amplitude, frequency, command, h,
                      cycles + 1.0, out)
    last = out[cycles * per:]
    energy = float(np.sum(0.5 * (last[1:, 2] + last[:-1, 2]) * np.diff(last[:, 1])))
    return energy / (math.pi * 2.0 * math.pi * frequency * amplitude**2)
