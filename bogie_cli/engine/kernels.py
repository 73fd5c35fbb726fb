"""The compiled engine: one right-hand side for any topology described by plain arrays, and a
fixed-step RK4 integrator with in-kernel output decimation and divergence checks.

Array layout (built by ``engine.assembly``; documented in :class:`engine.model.AssembledModel`):

* ``bod`` (nb, 6): mass [kg], Ixx, Iyy, Izz [kg m^2], longitudinal offset of the body reference
  from the vehicle reference [m], height of the body reference above the rail [m].
* Full body coordinates: 6 per body (x, y, z, roll, pitch, yaw), relative to the track frame at
  the body's station ``s_b = V t + offset``. ``tmap`` rows (full index, dof, kinematic coefficient,
  force coefficient) map the independent DOFs to them; the force coefficient is zero where a
  coordinate is held by the rails (model A wheelset roll, thesis Eq. 1), whose reaction is the
  contact normal force. ``pmap`` rows (full index, track row, coefficient) add prescribed motion
  from the track irregularities (rows ``TR_AL..TR_GD``; velocities use ``row + 9``, the distance
  derivative, times V).
* Force elements ``eli`` (type, body i, body j or -1 for the track frame, axis 0-5, aux) and
  ``elf`` (point on i (3), point on j (3), stiffness, damping, clearance, spare). Deflection
  d = u_i - u_j of the two points along ``axis``, both expressed in the track frame at the
  element station (body i station + its point's x), with the track curvature and cant-change
  terms (a point at offset p sees the centre line displaced by ~kappa p^2/2 and the tangent
  rotated by ~kappa p; computed from the integrated heading, exact in transitions).
* Contacts ``coi`` (wheelset body, mode, law, flags) and ``cof`` (see ``C_*`` indices).
* Controlled elements (``E_MR_DAMPER``): controller table ``ctl_i``/``ctl_f`` and sensor map
  ``smap_i``/``smap_f`` (layout in :mod:`bogie_cli.control.layout`); their discrete states are
  advanced once per step by :func:`_control_step` after the RK4 update, and each RK4 stage
  advances a copy of them to its own time along its own stroke (the stage slot of the
  scratch array, :func:`work_size`).

The kernels take the model as one structured argument, :data:`KernelModel` (a namedtuple of
the arrays above, built by ``AssembledModel.kernel_model``; its fields are listed once, in
:data:`KERNEL_MODEL_FIELDS`). Element forces are evaluated by :func:`_element_force` and each
wheel-rail contact by :func:`_wheel_rail_contact`, both compiled functions of their own.
New element types (MR dampers with a control law, bump stops with other laws, bushings with
more internal states) are new ``E_*`` codes in :func:`_element_force`; the kernel structure
does not change. Internal element states live after the DOF velocities in the state vector.

Reference counts: numba increments and decrements the reference count of every array argument
on entry to and exit from a compiled function (an atomic operation each) and prunes the pairs
only in small functions; in the contact and element functions, which call others, they stayed,
and perf put 28 % of model A's integration time in them. The functions of the right-hand side
and of the accelerometers are therefore compiled with ``_nrt=False``: they take arrays owned
by their caller, never allocate and never return an array, so they need no reference
counting. The arithmetic is unchanged (results bitwise identical).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from bogie_cli.contact.polach import polach_nb
from bogie_cli.contact.saturation import johnson_vermeulen_factor
from bogie_cli.control.dampers import (
    N_DAMPER_STATES,
    damper_advance,
    damper_force,
    damper_force_corrected,
    damper_initial_states,
    damper_stage_force,
)
from bogie_cli.control.laws import N_LAW_PARAMS, N_SIGNALS, command
from bogie_cli.control.layout import (
    CS_COMMAND,
    CS_FORCE,
    CS_POWER,
    CS_RATE,
    CS_STROKE,
    CT_DAMPER,
    CT_ELEMENT,
    CT_LAW,
    CT_NSMAP,
    CT_SMAP,
    CT_STATE,
    CTL_LAW,
    N_CTL_STATES,
    SM_BODY,
    SM_QUANTITY,
    SM_SIGNAL,
    SM_SOURCE,
    SM_STATE,
    SRC_BODY,
    SRC_ELEMENT,
    SRC_POINT_I,
)
from bogie_cli.control.sensors import N_SENSOR_HEADER, SN_DELAY_STEPS, sensor_measure
from bogie_cli.units import GRAVITY
from bogie_cli.vehicle.codes import (  # noqa: F401  (re-exported for callers)
    C_B,
    C_BRAIL,
    C_CCONE,
    C_CH,
    C_CLEAR,
    C_CN,
    C_DELTA0,
    C_DMAX,
    C_F11,
    C_F22,
    C_F23,
    C_F33,
    C_G,
    C_KA,
    C_KFL,
    C_KS,
    C_LAM,
    C_MU,
    C_NU,
    C_PA,
    C_PB,
    C_PX,
    C_QS,
    C_R0,
    C_SCONE,
    C_SHARE,
    CM_ELASTIC,
    CM_ELASTIC_TABLE,
    CM_RIGID,
    CM_TABLE,
    CT2_A_L,
    CT2_B_L,
    CT2_C11_L,
    CT2_C22_L,
    CT2_C23_L,
    CT2_C33_L,
    CT2_D_L,
    CT2_H_L,
    CT2_K_L,
    CT2_R_L,
    CT2_W_L,
    CT2_Y_L,
    CT_A_L,
    CT_A_R,
    CT_B_L,
    CT_B_R,
    CT_C11_L,
    CT_C11_R,
    CT_C22_L,
    CT_C22_R,
    CT_C23_L,
    CT_C23_R,
    CT_C33_L,
    CT_C33_R,
    CT_D_L,
    CT_D_R,
    CT_H_L,
    CT_H_R,
    CT_K_L,
    CT_K_R,
    CT_R_L,
    CT_R_R,
    CT_Y_L,
    CT_Y_R,
    E_CONSTANT,
    E_MR_DAMPER,
    E_ROTATIONAL,
    E_SERIAL,
    E_TABLE,
    E_TRANSLATIONAL,
    EL_FULL_TERMS,
    FLAG_GRAVITY,
    FLAG_ROLL_RATE,
    FLAG_SPIN,
    FLAG_STATIC_CREEP,
    LAW_LINEAR,
    LAW_POLACH,
    LAW_SHE,
    LAW_VJ,
    N_CONTACT_OUT,
    N_CONTACT_PARAMS,
    N_TRACK_ROWS,
    O2_FX,
    O2_FY,
    O2_MZ,
    O2_SPIN,
    O2_XIX,
    O2_XIY,
    O_APPROACH,
    O_FL_ANGLE,
    O_FL_FX,
    O_FL_N,
    O_FL_Q,
    O_FL_Y,
    O_FX,
    O_FY,
    O_MZ,
    O_N,
    O_N2,
    O_Q,
    O_SPIN,
    O_XIX,
    O_XIY,
    O_Y,
    O_YREL,
    ST_LATERAL,
    ST_LIFT,
    ST_NAN,
    ST_OK,
    ST_PENETRATION,
    TR_AL,
    TR_CANT,
    TR_CL,
    TR_COSCANT,
    TR_DCANT,
    TR_DD_AL,
    TR_DD_CL,
    TR_DD_VL,
    TR_DDCANT,
    TR_DERIV_SHIFT,
    TR_DKAPPA,
    TR_GD,
    TR_HEADING,
    TR_KAPPA,
    TR_LATERAL,
    TR_SINCANT,
    TR_VL,
)


@njit(cache=True)
def _locate(start, step, n, s):
    u = (s - start) / step
    if u <= 0.0:
        return 0, 0.0
    if u >= n - 1:
        return n - 2, 1.0
    i = int(u)
    return i, u - i


@njit(cache=True, _nrt=False)
def _val(trk, row, i, w):
    # Called with constant rows, numba compiles one specialisation per literal row (22); inlined
    # instead (inline="always") the numba-level inlining at every call site cost as much
    # compile time as the specialisations, so it stays a function.
    return trk[row, i] * (1.0 - w) + trk[row, i + 1] * w


@njit(cache=True, _nrt=False)
def _stations(t, speed, stoff, trk, start, step, trows, stv):
    """Interpolate the track rows ``trows`` at every station s = V t + offset (stv[k, row]).

    ``trows`` lists the rows that are not zero over the whole table (a tangent track without
    cant has eight zero rows); the others stay at the zero the scratch array starts with,
    which is what their interpolation gives.
    """
    n = trk.shape[1]
    for k in range(stoff.shape[0]):
        i, w = _locate(start, step, n, speed * t + stoff[k])
        for r in range(trows.shape[0]):
            row = trows[r]
            stv[k, row] = trk[row, i] * (1.0 - w) + trk[row, i + 1] * w


@njit(cache=True, _nrt=False)
def _point_motion(full, fullv, b, px, py, pz, bod, stb, stp, stv, speed, out):
    """Displacement (out[0:6]) and velocity (out[6:12]) of a body point, in the track frame at
    the point's station ``stp`` (the body's station is ``stb``)."""
    if b < 0:
        for k in range(12):
            out[k] = 0.0
        return
    o = 6 * b
    th_b = stv[stb, TR_HEADING]
    dpsi = stv[stp, TR_HEADING] - th_b
    dy = stv[stp, TR_LATERAL] - stv[stb, TR_LATERAL] - th_b * px
    dphi = stv[stp, TR_CANT] - stv[stb, TR_CANT]
    k_b = stv[stb, TR_KAPPA]
    rdpsi = speed * (stv[stp, TR_KAPPA] - k_b)
    rdy = speed * (dpsi - k_b * px)
    rdphi = speed * (stv[stp, TR_DCANT] - stv[stb, TR_DCANT])
    h = bod[b, 5] + pz
    x, y, z = full[o], full[o + 1], full[o + 2]
    ph, th, ps = full[o + 3], full[o + 4], full[o + 5]
    out[0] = x + th * pz - ps * py + dpsi * py
    out[1] = y + ps * px - ph * pz - dy + dphi * h
    out[2] = z + ph * py - th * px - dphi * py
    out[3] = ph - dphi
    out[4] = th
    out[5] = ps - dpsi
    x, y, z = fullv[o], fullv[o + 1], fullv[o + 2]
    ph, th, ps = fullv[o + 3], fullv[o + 4], fullv[o + 5]
    out[6] = x + th * pz - ps * py + rdpsi * py
    out[7] = y + ps * px - ph * pz - rdy + rdphi * h
    out[8] = z + ph * py - th * px - rdphi * py
    out[9] = ph - rdphi
    out[10] = th
    out[11] = ps - rdpsi


@njit(cache=True, _nrt=False)
def _axis_motion(full, fullv, b, px, py, pz, bod, stb, stp, stv, speed, axis):
    """Displacement and velocity of a body point along one axis (0-5), as in _point_motion."""
    if b < 0:
        return 0.0, 0.0
    o = 6 * b
    if axis == 0:
        dpsi = stv[stp, TR_HEADING] - stv[stb, TR_HEADING]
        rdpsi = speed * (stv[stp, TR_KAPPA] - stv[stb, TR_KAPPA])
        return (
            full[o] + full[o + 4] * pz - full[o + 5] * py + dpsi * py,
            fullv[o] + fullv[o + 4] * pz - fullv[o + 5] * py + rdpsi * py,
        )
    if axis == 1:
        th_b = stv[stb, TR_HEADING]
        dpsi = stv[stp, TR_HEADING] - th_b
        dy = stv[stp, TR_LATERAL] - stv[stb, TR_LATERAL] - th_b * px
        dphi = stv[stp, TR_CANT] - stv[stb, TR_CANT]
        rdy = speed * (dpsi - stv[stb, TR_KAPPA] * px)
        rdphi = speed * (stv[stp, TR_DCANT] - stv[stb, TR_DCANT])
        h = bod[b, 5] + pz
        return (
            full[o + 1] + full[o + 5] * px - full[o + 3] * pz - dy + dphi * h,
            fullv[o + 1] + fullv[o + 5] * px - fullv[o + 3] * pz - rdy + rdphi * h,
        )
    if axis == 2:
        dphi = stv[stp, TR_CANT] - stv[stb, TR_CANT]
        rdphi = speed * (stv[stp, TR_DCANT] - stv[stb, TR_DCANT])
        return (
            full[o + 2] + full[o + 3] * py - full[o + 4] * px - dphi * py,
            fullv[o + 2] + fullv[o + 3] * py - fullv[o + 4] * px - rdphi * py,
        )
    if axis == 3:
        return (
            full[o + 3] - (stv[stp, TR_CANT] - stv[stb, TR_CANT]),
            fullv[o + 3] - speed * (stv[stp, TR_DCANT] - stv[stb, TR_DCANT]),
        )
    if axis == 4:
        return full[o + 4], fullv[o + 4]
    return (
        full[o + 5] - (stv[stp, TR_HEADING] - stv[stb, TR_HEADING]),
        fullv[o + 5] - speed * (stv[stp, TR_KAPPA] - stv[stb, TR_KAPPA]),
    )


@njit(cache=True, _nrt=False)
def _apply(force, b, axis, px, py, pz, f):
    """Add a force f along ``axis`` (0-2) or a moment about axis-3 (3-5) at a body point."""
    if b < 0:
        return
    o = 6 * b
    if axis == 0:
        force[o] += f
        force[o + 4] += f * pz
        force[o + 5] -= f * py
    elif axis == 1:
        force[o + 1] += f
        force[o + 5] += f * px
        force[o + 3] -= f * pz
    elif axis == 2:
        force[o + 2] += f
        force[o + 3] += f * py
        force[o + 4] -= f * px
    else:
        force[o + axis] += f


@njit(cache=True, _nrt=False)
def _table_force(ftab, ftab_n, idx, d):
    """Symmetric piecewise-linear table: force for |d|, sign of d; extrapolates the last slope."""
    a = abs(d)
    n = ftab_n[idx]
    if a <= ftab[idx, 0, 0]:
        return 0.0
    j = 0
    while j < n - 2 and a > ftab[idx, j + 1, 0]:
        j += 1
    x0, f0 = ftab[idx, j, 0], ftab[idx, j, 1]
    x1, f1 = ftab[idx, j + 1, 0], ftab[idx, j + 1, 1]
    f = f0 + (f1 - f0) * (a - x0) / (x1 - x0)
    return f if d > 0 else -f


#: Fields of the kernel model, in order: the one definition of the compiled kernels' model
#: argument (:class:`KernelModel`). A new array is one edit here and one in
#: ``AssembledModel.kernel_model``.
KERNEL_MODEL_FIELDS = (
    "bod", "tmap", "pmap", "minv", "eli", "elf", "ftab", "ftab_n", "coi", "cof", "stoff", "bst",
    "eidx", "ecoef", "etps", "etpr", "etpc", "etvs", "etvr", "etvc", "ctab", "ctg", "acc", "trk",
    "start", "step", "ndof", "ktab", "ctl_i", "ctl_f", "smap_i", "smap_f", "trows",
)

#: The model as one structured argument of the compiled kernels (a namedtuple of arrays, which
#: numba passes as one typed tuple). ``start``/``step`` are the track grid [m], ``ndof`` the
#: number of independent DOFs, ``trows`` the track rows that are not zero over the whole
#: table (int64); every other field is documented in the module docstring.
KernelModel = namedtuple("KernelModel", KERNEL_MODEL_FIELDS)

#: Fields that a batch of designs of one topology may vary (stacked with a leading axis).
PER_DESIGN_FIELDS = ("bod", "minv", "elf", "cof")


@njit(cache=True)
def _design(m, d):
    """Design ``d`` of a batch model whose per-design fields carry a leading design axis."""
    return KernelModel(m.bod[d], m.tmap, m.pmap, m.minv[d], m.eli, m.elf[d], m.ftab, m.ftab_n,
                       m.coi, m.cof[d], m.stoff, m.bst, m.eidx, m.ecoef, m.etps, m.etpr, m.etpc,
                       m.etvs, m.etvr, m.etvc, m.ctab, m.ctg, m.acc, m.trk, m.start, m.step,
                       m.ndof, m.ktab, m.ctl_i, m.ctl_f, m.smap_i, m.smap_f, m.trows)


@njit(cache=True, _nrt=False)
def _element_force(eli, elf, ftab, ftab_n, ndof, e, d, dd, x, dx, ctl_i, ctl_f, stage):
    """Force of element ``e`` at deflection ``d`` and rate ``dd`` along its axis [N or N m].

    Element types are the ``E_*`` codes; an element with internal states writes their rates
    into ``dx`` (after the DOF velocities). New element types are new branches here.
    ``stage`` is the stage slot of the scratch array: the stage time minus the step start [s],
    then scratch for the controlled dampers.
    (Not inlined: :func:`_element_forces` evaluates the linear types itself and calls this
    only for the others; the type chain inlined into the element loop made that loop 2.5
    times slower for model B's 44 elements, most of them linear.)
    """
    typ = eli[e, 0]
    if typ == E_TRANSLATIONAL or typ == E_ROTATIONAL:
        return elf[e, 6] * d + elf[e, 7] * dd
    if typ == E_TABLE:
        return _table_force(ftab, ftab_n, eli[e, 4], d) + elf[e, 7] * dd
    if typ == E_SERIAL:
        k = 2 * ndof + eli[e, 4]
        f = elf[e, 6] * (d - x[k])
        dx[k] = f / elf[e, 7]
        return f
    if typ == E_CONSTANT:
        return elf[e, 6]
    if typ == E_MR_DAMPER:
        # parallel passive spring plus the damper force from its states at the step start
        # (_control_step) advanced to the stage time along the stage's stroke, so that the
        # force is a function of the stage's state (the first-order stroke correction of the
        # held states missed z's relaxation within the step: first order in h, 5 % low in
        # damper force rms at 1 ms on model A; bogie_cli.control)
        c = eli[e, 4]
        o = 2 * ndof + ctl_i[c, CT_STATE]
        tau = stage[0]
        if tau > 0.0:
            return elf[e, 6] * d + damper_stage_force(
                ctl_i[c, CT_DAMPER], ctl_f[c], x[o:o + N_DAMPER_STATES], x[o + CS_STROKE],
                x[o + CS_RATE], d, dd, x[o + CS_COMMAND], tau, stage[1:])
        # outside the integrator's stages (a Jacobian, a single evaluation): the held states
        # corrected to first order for the stroke travelled since they were set
        return elf[e, 6] * d + damper_force_corrected(
            ctl_i[c, CT_DAMPER], ctl_f[c], x[o:o + N_DAMPER_STATES], d, dd,
            d - x[o + CS_STROKE])
    return 0.0


@njit(cache=True, _nrt=False)
def _element_forces(eli, elf, ftab, ftab_n, ndof, eidx, ecoef, etps, etpr, etpc, etvs, etvr,
                    etvc, x, speed, full, fullv, stv, force, dx, eout, record, ctl_i, ctl_f,
                    stage):
    """All force elements: deflections from their linear maps, forces, virtual work; force
    [N or N m] and deflection [m or rad] of each element into ``eout`` (ne, 2) when
    ``record``. (The model's arrays are passed one by one: handing the whole model tuple to a
    function that is not inlined made the right-hand side five times slower.)"""
    for e in range(eli.shape[0]):
        d = 0.0
        dd = 0.0
        nfull = eidx[e, EL_FULL_TERMS]
        for k in range(nfull):
            d += ecoef[e, k] * full[eidx[e, k]]
            dd += ecoef[e, k] * fullv[eidx[e, k]]
        for k in range(eidx[e, EL_FULL_TERMS + 1]):
            d += etpc[e, k] * stv[etps[e, k], etpr[e, k]]
        for k in range(eidx[e, EL_FULL_TERMS + 2]):
            dd += speed * etvc[e, k] * stv[etvs[e, k], etvr[e, k]]
        typ = eli[e, 0]
        if typ == E_TRANSLATIONAL or typ == E_ROTATIONAL:
            # the common linear spring-damper in the loop itself (same expression as in
            # _element_force, so the results are identical)
            f = elf[e, 6] * d + elf[e, 7] * dd
        else:
            f = _element_force(eli, elf, ftab, ftab_n, ndof, e, d, dd, x, dx, ctl_i, ctl_f,
                               stage)
        if record:
            eout[e, 0] = f
            eout[e, 1] = d
        for k in range(nfull):
            force[eidx[e, k]] -= f * ecoef[e, k]


@njit(cache=True, inline="always")
def _record_contact(out, yyl, yyr, ql, qr, fxl, fxr, fyl, fyr, mzl, mzr, xil, xir, xiyl, xiyr,
                    spl, spr, nl, nr, yl, yr):
    """Store one wheelset's contact outputs (left row 0, right row 1; ``O_*`` columns)."""
    out[0, O_Y] = yyl
    out[1, O_Y] = yyr
    out[0, O_Q] = ql
    out[1, O_Q] = qr
    out[0, O_FX] = fxl
    out[1, O_FX] = fxr
    out[0, O_FY] = fyl
    out[1, O_FY] = fyr
    out[0, O_MZ] = mzl
    out[1, O_MZ] = mzr
    out[0, O_XIX] = xil
    out[1, O_XIX] = xir
    out[0, O_XIY] = xiyl
    out[1, O_XIY] = xiyr
    out[0, O_SPIN] = spl
    out[1, O_SPIN] = spr
    out[0, O_N] = nl
    out[1, O_N] = nr
    out[0, O_YREL] = yl
    out[1, O_YREL] = yr


@njit(cache=True, _nrt=False)
def _creep_forces(ktab, law, p, a, b, normal, xi, eta, phi, speed, c11, c22, c23, c33):
    """Creep forces of one contact from its own Hertz ellipse [N, N, N m].

    Kalker's linear theory with the contact's coefficients (f11 = G c^2 C11, f22 = G c^2 C22,
    f23 = G c^3 C23, f33 = G c^4 C33, c = sqrt(ab); thesis section 3.3), saturated by Polach
    (2000) for ``LAW_POLACH``. Polach gives no spin moment; Mz is the linear one scaled by the
    Polach saturation of the creep force (the ratio of saturated to linear force, <= 1).
    """
    if normal <= 0.0:
        return 0.0, 0.0, 0.0
    g = p[C_G]
    cc = math.sqrt(a * b)
    f11 = g * cc * cc * c11
    f22 = g * cc * cc * c22
    f23 = g * cc * cc * cc * c23
    f33 = g * cc * cc * cc * cc * c33
    fx = -f11 * xi
    fy = -f22 * eta - f23 * phi
    mz = f23 * eta - f33 * phi
    if law == LAW_POLACH:
        lin = math.sqrt(fx * fx + fy * fy)
        fx, fy, _ = polach_nb(a, b, normal, p[C_MU], xi, eta, phi, g, p[C_NU], p[C_KA],
                              p[C_KS], p[C_PA], p[C_PB], speed, ktab)
        if lin > 0.0:
            mz *= min(1.0, math.sqrt(fx * fx + fy * fy) / lin)
    elif law != LAW_LINEAR:
        f = johnson_vermeulen_factor(math.sqrt(fx * fx + fy * fy), normal, p[C_MU])
        fx *= f
        fy *= f
        mz *= f
    return fx, fy, mz


@njit(cache=True)
def _second_patch(ctab, ctg, ktab, law, flags, p, side, i, w, vx, vy, vz, vph, vth, vps, yaw,
                  dvl, dcroll, dal, dgd, kap, speed, r0, approach):
    """:func:`_second_patch_full`'s forces, normal force, angle and normal approach (its
    first seven values)."""
    r = _second_patch_full(ctab, ctg, ktab, law, flags, p, side, i, w, vx, vy, vz, vph, vth,
                           vps, yaw, dvl, dcroll, dal, dgd, kap, speed, r0, approach)
    return r[0], r[1], r[2], r[3], r[4], r[5], r[6]


# (Not inlined: it runs only while a second branch touches; inlined twice it would grow
# _elastic_table_contact by two copies of a body that most evaluations skip.)
@njit(cache=True, _nrt=False)
def _second_patch_full(ctab, ctg, ktab, law, flags, p, side, i, w, vx, vy, vz, vph, vth, vps,
                       yaw, dvl, dcroll, dal, dgd, kap, speed, r0, approach):
    """Second Hertz patch of one wheel (two-point contact: flange and tread, or two tread
    branches) from the table's second branch, once the wheel's approach closes its gap.

    ``approach`` is the branch's vertical approach dz0 + (z_r + y_c2 phi_r - g2) - (z + y_c2
    phi) [m] (> 0: in contact). The patch has its own normal approach (that times
    cos(delta2)), Hertz constant, ellipse and Kalker coefficients, contact angle, and
    creepages from its own contact point: its rolling radius r2 gives the longitudinal
    creepage -(r2 - r0)/r0, large on the flange. While the approach stays below the ridge
    between the two gap minima (``CT2_W``) the two interpenetration regions are separate
    Hertz patches; beyond it they are one conformal region, which the main patch describes,
    so the second patch's normal force is handed over linearly over that range (weight 1 -
    approach/W2, continuous and 0 once the regions join).

    Returns fx, Y, Q, Mz about the vertical (rail on wheel, track axes) and the patch's
    normal force and contact angle [N, N, N, N m, N, rad], its normal approach [m], then its
    lateral creep force in the contact plane [N], spin moment about its normal [N m] and its
    creepages xi, eta [1] and spin [1/m] (what its wear number T gamma needs; the creepages
    are 0 where the patch carries no load).
    """
    sigma = 1.0 - 2.0 * side
    reach = _val(ctab, CT2_W_L + side, i, w)
    if reach <= 0.0 or approach >= reach:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    d2 = _val(ctab, CT2_D_L + side, i, w)
    sin2, cos2 = math.sin(d2), math.cos(d2)
    r2 = _val(ctab, CT2_R_L + side, i, w)
    b2 = sigma * _val(ctab, CT2_Y_L + side, i, w)
    slope = (ctab[CT2_H_L + side, i + 1] - ctab[CT2_H_L + side, i]) / ctg[1]
    vzw = vz - dvl + sigma * b2 * (vph - dcroll)
    normal_approach = approach * cos2
    rate = (slope * (vy - dal - sigma * 0.5 * dgd) - vzw) * cos2
    weight = 1.0 - approach / reach
    n2 = weight * max(_val(ctab, CT2_K_L + side, i, w) * normal_approach**1.5
                      + p[C_CN] * rate, 0.0)
    xi = (-sigma * kap * b2 + vx / speed - sigma * b2 * vps / speed - (r2 - r0) / r0
          - r2 * vth / speed)
    lat = (vy + r2 * vph) / speed - yaw
    eta = lat * cos2 + sigma * vzw / speed * sin2
    spin = 0.0
    if (flags & FLAG_SPIN) != 0:
        spin = (vps + speed * kap) / speed * cos2 - sigma * sin2 / r0
    cube = n2 ** (1.0 / 3.0)
    fx, fy, mz = _creep_forces(
        ktab, law, p, _val(ctab, CT2_A_L + side, i, w) * cube,
        _val(ctab, CT2_B_L + side, i, w) * cube, n2, xi, eta, spin, speed,
        _val(ctab, CT2_C11_L + side, i, w), _val(ctab, CT2_C22_L + side, i, w),
        _val(ctab, CT2_C23_L + side, i, w), _val(ctab, CT2_C33_L + side, i, w))
    yy = fy * cos2 - sigma * n2 * sin2
    q = n2 * cos2 + sigma * fy * sin2
    if n2 <= 0.0:
        xi = eta = spin = 0.0
    return fx, yy, q, mz * cos2, n2, d2, normal_approach, fy, mz, xi, eta, spin


@njit(cache=True, inline="always")
def _second_patch_wheel(ctab, ctg, ktab, law, flags, p, side, i, w, dz0, zrel, phrel, vx, vy,
                        vz, vph, vth, vps, yaw, dvl, dcroll, dal, dgd, kap, speed, r0, force, b,
                        px):
    """Second patch of one wheel (``side`` 0 left, 1 right) inside
    :func:`_elastic_table_contact`: its vertical approach at the branch's own lateral
    position, the patch (:func:`_second_patch_full`) and its forces applied to the wheelset
    body. Returns the patch's values (as :func:`_second_patch_full`, without Mz about the
    vertical and the approach) and whether its normal approach exceeds ``C_DMAX``.
    """
    # The height line lies 1 m below where there is no branch, so this test is the only cost
    # then.
    a2 = dz0 + _val(ctab, CT2_H_L + side, i, w) - zrel - _val(ctab, CT2_Y_L + side, i, w) * phrel
    if a2 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False
    x2, y2, q2, mz2, n2, d2, ap2, fy2, ms2, xi2, eta2, sp2 = _second_patch_full(
        ctab, ctg, ktab, law, flags, p, side, i, w, vx, vy, vz, vph, vth, vps, yaw, dvl,
        dcroll, dal, dgd, kap, speed, r0, a2)
    if n2 > 0.0:
        r2 = _val(ctab, CT2_R_L + side, i, w)
        b2 = _val(ctab, CT2_Y_L + side, i, w)
        _apply(force, b, 0, px, b2, -r2, x2)
        _apply(force, b, 1, px, b2, -r2, y2)
        _apply(force, b, 2, px, b2, -r2, q2)
        force[6 * b + 5] += mz2
    return x2, y2, q2, n2, d2, fy2, ms2, xi2, eta2, sp2, ap2 > p[C_DMAX]


@njit(cache=True, _nrt=False)
def _elastic_table_contact(coi, cof, bod, bst, ctab, ctg, ktab, c, speed, full, fullv, stv,
                           force, mc, cout, record):
    """Real-profile wheel-rail contact with elastic (Hertzian) normal contact per wheel.

    Geometry from the rigid contact table at each wheel's own lateral position relative to
    its rail (alignment and gauge deviation): rolling radius, contact angle, contact point,
    curvatures. The wheelset's vertical position and roll are free: a wheel's vertical
    approach is the rigid table's contact height line at its position, z_r + y_c phi_r, minus
    the wheel point's height z + y_c phi relative to the rail (level and cross level), plus
    the static approach; the normal approach is that times cos(contact angle) (first order in
    the deviation from the rigid solution). N = K delta^1.5 + c_n d(delta)/dt with K from the
    contact point's curvatures. Creepages are resolved in the contact plane (Kalker, thesis
    Eq. 15, with the wheel point's vertical velocity), creep forces come from the current
    ellipse (:func:`_creep_forces`) and their vertical components enter Q. Two-point contact:
    where the table has a second branch for a wheel (rows ``CT2_*``), a second Hertz patch
    (:func:`_second_patch`) adds its forces once the wheel's approach at the branch's own
    lateral position closes the branch's gap; the recorded Y and Q are the wheel's totals,
    N, the creep forces and creepages the main patch's, and the second patch's creep forces
    and creepages have columns of their own (``O2_*``, for its share of the wear number).

    Returns the larger |lateral displacement of a wheel relative to its rail| [m], or +inf
    when a wheel's normal approach exceeds ``C_DMAX`` (the table no longer describes it).
    """
    b = coi[c, 0]
    law = coi[c, 2]
    flags = coi[c, 3]
    p = cof[c]
    r0 = p[C_R0]
    px = p[C_PX]
    kc = coi[c, 4]
    _point_motion(full, fullv, b, px, 0.0, 0.0, bod, bst[b], kc, stv, speed, mc)
    kap = stv[kc, TR_KAPPA]
    al = stv[kc, TR_AL]
    vl = stv[kc, TR_VL]
    cl = stv[kc, TR_CL]
    gd = stv[kc, TR_GD]
    yl = mc[1] - al - 0.5 * gd
    yr = mc[1] - al + 0.5 * gd
    yabs = max(abs(yl), abs(yr))
    n = ctab.shape[1]
    il, wl = _locate(ctg[0], ctg[1], n, yl)
    ir, wr = _locate(ctg[0], ctg[1], n, yr)
    rl = _val(ctab, CT_R_L, il, wl)
    rr = _val(ctab, CT_R_R, ir, wr)
    dl = _val(ctab, CT_D_L, il, wl)
    dr = _val(ctab, CT_D_R, ir, wr)
    sin_l, cos_l = math.sin(dl), math.cos(dl)
    sin_r, cos_r = math.sin(dr), math.cos(dr)
    bl = _val(ctab, CT_Y_L, il, wl)
    br = -_val(ctab, CT_Y_R, ir, wr)
    # Slopes of the contact height lines (for the approach rate) [1].
    sl = (ctab[CT_H_L, il + 1] - ctab[CT_H_L, il]) / ctg[1]
    sr = (ctab[CT_H_R, ir + 1] - ctab[CT_H_R, ir]) / ctg[1]
    croll = cl / (2.0 * p[C_BRAIL])
    zrel = mc[2] - vl
    phrel = mc[3] - croll
    dvl = speed * stv[kc, TR_VL + TR_DERIV_SHIFT]
    dcroll = speed * stv[kc, TR_CL + TR_DERIV_SHIFT] / (2.0 * p[C_BRAIL])
    dal = speed * stv[kc, TR_AL + TR_DERIV_SHIFT]
    dgd = speed * stv[kc, TR_GD + TR_DERIV_SHIFT]
    vx, vy, vz = mc[6], mc[7], mc[8]
    vph, vth, vps = mc[9], mc[10], mc[11]
    # Vertical velocity of each wheel's contact point relative to its rail [m/s].
    vzl = vz - dvl + bl * (vph - dcroll)
    vzr = vz - dvl - br * (vph - dcroll)
    # Normal approaches: static approach + (table contact height - wheel point height).
    dz0 = p[C_DELTA0]
    appl = (dz0 + _val(ctab, CT_H_L, il, wl) - zrel - bl * phrel) * cos_l
    appr = (dz0 + _val(ctab, CT_H_R, ir, wr) - zrel + br * phrel) * cos_r
    ratel = (sl * (vy - dal - 0.5 * dgd) - vzl) * cos_l
    rater = (sr * (vy - dal + 0.5 * dgd) - vzr) * cos_r
    nl = 0.0
    nr = 0.0
    if appl > 0.0:
        nl = max(_val(ctab, CT_K_L, il, wl) * appl**1.5 + p[C_CN] * ratel, 0.0)
    if appr > 0.0:
        nr = max(_val(ctab, CT_K_R, ir, wr) * appr**1.5 + p[C_CN] * rater, 0.0)
    if appl > p[C_DMAX] or appr > p[C_DMAX]:
        yabs = math.inf
    # Creepages in each contact plane (thesis Eq. 15; the lateral one includes the contact
    # point's vertical slip velocity, sin(delta) of it lies in the tangent plane).
    xil = -kap * bl + vx / speed - bl * vps / speed - (rl - r0) / r0 - rl * vth / speed
    xir = kap * br + vx / speed + br * vps / speed - (rr - r0) / r0 - rr * vth / speed
    latl = (vy + rl * vph) / speed - mc[5]
    latr = (vy + rr * vph) / speed - mc[5]
    etal = latl * cos_l + vzl / speed * sin_l
    etar = latr * cos_r - vzr / speed * sin_r
    spl = 0.0
    spr = 0.0
    if (flags & FLAG_SPIN) != 0:
        spl = (vps + speed * kap) / speed * cos_l - sin_l / r0
        spr = (vps + speed * kap) / speed * cos_r + sin_r / r0
    cube_l = nl ** (1.0 / 3.0)
    cube_r = nr ** (1.0 / 3.0)
    if (flags & FLAG_STATIC_CREEP) != 0:
        # Constant coefficients (model A's): the ellipse of the static wheel load; the
        # saturation still sees the current normal force.
        cube_l = (p[C_QS] / cos_l) ** (1.0 / 3.0)
        cube_r = (p[C_QS] / cos_r) ** (1.0 / 3.0)
    fxl, fyl, mzl = _creep_forces(
        ktab, law, p, _val(ctab, CT_A_L, il, wl) * cube_l, _val(ctab, CT_B_L, il, wl) * cube_l, nl,
        xil, etal, spl, speed, _val(ctab, CT_C11_L, il, wl), _val(ctab, CT_C22_L, il, wl),
        _val(ctab, CT_C23_L, il, wl), _val(ctab, CT_C33_L, il, wl))
    fxr, fyr, mzr = _creep_forces(
        ktab, law, p, _val(ctab, CT_A_R, ir, wr) * cube_r, _val(ctab, CT_B_R, ir, wr) * cube_r, nr,
        xir, etar, spr, speed, _val(ctab, CT_C11_R, ir, wr), _val(ctab, CT_C22_R, ir, wr),
        _val(ctab, CT_C23_R, ir, wr), _val(ctab, CT_C33_R, ir, wr))
    # Backstop beyond the tabulated range (the table holds the flange contact itself).
    ffl = 0.0
    ffr = 0.0
    if yl > p[C_CLEAR]:
        ffl = -p[C_KFL] * (yl - p[C_CLEAR])
    if yr < -p[C_CLEAR]:
        ffr = -p[C_KFL] * (yr + p[C_CLEAR])
    # Rail forces on the wheels in track axes: normal along (0, -+sin, cos), lateral creep
    # along the contact plane's lateral axis (0, cos, +-sin).
    yyl = fyl * cos_l - nl * sin_l + ffl
    yyr = fyr * cos_r + nr * sin_r + ffr
    ql = nl * cos_l + fyl * sin_l
    qr = nr * cos_r - fyr * sin_r
    _apply(force, b, 0, px, bl, -rl, fxl)
    _apply(force, b, 1, px, bl, -rl, yyl)
    _apply(force, b, 2, px, bl, -rl, ql - p[C_QS])
    _apply(force, b, 0, px, -br, -rr, fxr)
    _apply(force, b, 1, px, -br, -rr, yyr)
    _apply(force, b, 2, px, -br, -rr, qr - p[C_QS])
    force[6 * b + 5] += mzl * cos_l + mzr * cos_r
    # Second patches (two-point contact): a wheel's second branch touches once the wheel's
    # vertical approach at the branch's own lateral position closes the branch's gap.
    x2l, y2l, q2l, n2l, d2l, fy2l, mz2l, xi2l, eta2l, sp2l, deep = _second_patch_wheel(
        ctab, ctg, ktab, law, flags, p, 0, il, wl, dz0, zrel, phrel, vx, vy, vz, vph, vth, vps,
        mc[5], dvl, dcroll, dal, dgd, kap, speed, r0, force, b, px)
    if deep:
        yabs = math.inf
    x2r, y2r, q2r, n2r, d2r, fy2r, mz2r, xi2r, eta2r, sp2r, deep = _second_patch_wheel(
        ctab, ctg, ktab, law, flags, p, 1, ir, wr, dz0, zrel, phrel, vx, vy, vz, vph, vth, vps,
        mc[5], dvl, dcroll, dal, dgd, kap, speed, r0, force, b, px)
    if deep:
        yabs = math.inf
    if record:
        out = cout[c]
        # Y and Q are the wheel's totals (EN 14363); N, the creep forces and creepages are
        # the main patch's; the flange patch is the steeper of the carrying patches.
        _record_contact(out, yyl + y2l, yyr + y2r, ql + q2l, qr + q2r, fxl, fxr, fyl, fyr, mzl,
                        mzr, xil, xir, etal, etar, spl, spr, nl, nr, yl, yr)
        out[0, O_APPROACH] = appl
        out[1, O_APPROACH] = appr
        out[0, O_N2] = n2l
        out[1, O_N2] = n2r
        _record_second_patch(out, 0, x2l, fy2l, mz2l, xi2l, eta2l, sp2l)
        _record_second_patch(out, 1, x2r, fy2r, mz2r, xi2r, eta2r, sp2r)
        if n2l > 0.0 and d2l > dl:
            _record_flange(out, 0, n2l, y2l, q2l, d2l, x2l)
        else:
            _record_flange(out, 0, nl, yyl - ffl, ql, dl, fxl)
        if n2r > 0.0 and d2r > dr:
            _record_flange(out, 1, n2r, y2r, q2r, d2r, x2r)
        else:
            _record_flange(out, 1, nr, yyr - ffr, qr, dr, fxr)
    return yabs


@njit(cache=True, inline="always")
def _record_second_patch(out, side, fx, fy, mz, xi, eta, spin):
    """Store the second patch's creep forces and creepages of one wheel (``O2_*`` columns)."""
    out[side, O2_FX] = fx
    out[side, O2_FY] = fy
    out[side, O2_MZ] = mz
    out[side, O2_XIX] = xi
    out[side, O2_XIY] = eta
    out[side, O2_SPIN] = spin


@njit(cache=True, inline="always")
def _record_flange(out, side, normal, lateral, vertical, angle, longitudinal):
    """Store the flange patch of one wheel (``O_FL_*`` columns)."""
    out[side, O_FL_FX] = longitudinal
    out[side, O_FL_N] = normal
    out[side, O_FL_Y] = lateral
    out[side, O_FL_Q] = vertical
    out[side, O_FL_ANGLE] = angle


@njit(cache=True, _nrt=False)
def _wheel_rail_contact(coi, cof, bod, bst, ctab, ctg, ktab, c, speed, full, fullv, stv, force,
                        mc, cout, record):
    """Wheel-rail contact ``c``: creepages, normal and creep forces of both wheels, applied to
    the wheelset body in ``force``; outputs into ``cout[c]`` when ``record``.

    Returns the larger |lateral displacement of a wheel relative to its rail| [m].
    """
    mode = coi[c, 1]
    if mode == CM_ELASTIC_TABLE:
        return _elastic_table_contact(coi, cof, bod, bst, ctab, ctg, ktab, c, speed, full,
                                      fullv, stv, force, mc, cout, record)
    b = coi[c, 0]
    law = coi[c, 2]
    flags = coi[c, 3]
    p = cof[c]
    r0, lam, bb = p[C_R0], p[C_LAM], p[C_B]
    px = p[C_PX]
    kc = coi[c, 4]
    _point_motion(full, fullv, b, px, 0.0, 0.0, bod, bst[b], kc, stv, speed, mc)
    kap = stv[kc, TR_KAPPA]
    al = stv[kc, TR_AL]
    vl = stv[kc, TR_VL]
    cl = stv[kc, TR_CL]
    gd = stv[kc, TR_GD]
    yl = mc[1] - al - 0.5 * gd
    yr = mc[1] - al + 0.5 * gd
    yabs = max(abs(yl), abs(yr))
    phrel = mc[3] - cl / (2.0 * p[C_BRAIL])
    grav = (flags & FLAG_GRAVITY) != 0
    spin_on = (flags & FLAG_SPIN) != 0
    # Contact angles atan(lambda) +- relative roll; sin/cos by the angle-sum rule with a
    # 4th-order expansion in the (small) roll, exact to ~phi^5/120.
    ph = phrel if grav else 0.0
    ph2 = ph * ph
    sph = ph * (1.0 - ph2 / 6.0)
    cph = 1.0 - 0.5 * ph2 * (1.0 - ph2 / 12.0)
    s0 = p[C_SCONE]
    c0 = p[C_CCONE]
    sin_l = s0 * cph + c0 * sph
    cos_l = c0 * cph - s0 * sph
    sin_r = s0 * cph - c0 * sph
    cos_r = c0 * cph + s0 * sph
    rl = r0 + lam * yl
    rr = r0 - lam * yr
    bl = bb
    br = bb
    if mode == CM_TABLE:
        # Real-profile contact: rolling radii, contact angles (wheelset roll included) and
        # contact-point lateral positions interpolated in the ContactTable at y - y_track.
        it, wt = _locate(ctg[0], ctg[1], ctab.shape[1], mc[1] - al)
        rl = _val(ctab, 0, it, wt)
        rr = _val(ctab, 1, it, wt)
        dlt = _val(ctab, 2, it, wt)
        drt = _val(ctab, 3, it, wt)
        sin_l, cos_l = math.sin(dlt), math.cos(dlt)
        sin_r, cos_r = math.sin(drt), math.cos(drt)
        bl = _val(ctab, 4, it, wt)
        br = -_val(ctab, 5, it, wt)
    # Creepages (linearised, thesis Eq. 15 for a wheelset on the moving track frame).
    vx, vy, vth, vps = mc[6], mc[7], mc[10], mc[11]
    xil = -kap * bl + vx / speed - bl * vps / speed - (rl - r0) / r0 - rl * vth / speed
    xir = kap * br + vx / speed + br * vps / speed - (rr - r0) / r0 - rr * vth / speed
    # The contact point sits r0 below the centre, so the wheelset's roll rate moves it
    # laterally (thesis Eq. 15); for a rail-held wheelset the roll rate follows its lateral
    # velocity through the cone and the cross-level rate (FLAG_ROLL_RATE; the classical
    # linear benchmark models leave the term out).
    lat_rate = vy
    if mode == CM_ELASTIC or (flags & FLAG_ROLL_RATE) != 0:
        lat_rate += r0 * mc[9]
    xiy = lat_rate / speed - mc[5]
    spl = 0.0
    spr = 0.0
    if spin_on:
        spl = (vps + speed * kap) / speed - sin_l / r0
        spr = (vps + speed * kap) / speed + sin_r / r0
    # Flange contact: stiff lateral spring beyond the clearance (+ gauge widening).
    ffl = 0.0
    ffr = 0.0
    if yl > p[C_CLEAR]:
        ffl = -p[C_KFL] * (yl - p[C_CLEAR])
    if yr < -p[C_CLEAR]:
        ffr = -p[C_KFL] * (yr + p[C_CLEAR])
    # Normal forces.
    if mode == CM_ELASTIC:
        pl = p[C_DELTA0] - (mc[2] + bb * mc[3]) + lam * yl + vl + 0.5 * cl
        pr = p[C_DELTA0] - (mc[2] - bb * mc[3]) - lam * yr + vl - 0.5 * cl
        # Penetration rates, for the normal contact damping (rail velocities from the
        # distance derivatives of the irregularities).
        dvl = speed * stv[kc, TR_VL + TR_DERIV_SHIFT]
        dcl = speed * stv[kc, TR_CL + TR_DERIV_SHIFT]
        dal = speed * stv[kc, TR_AL + TR_DERIV_SHIFT]
        dgd = speed * stv[kc, TR_GD + TR_DERIV_SHIFT]
        vpl = -(mc[8] + bb * mc[9]) + lam * (vy - dal - 0.5 * dgd) + dvl + 0.5 * dcl
        vpr = -(mc[8] - bb * mc[9]) - lam * (vy - dal + 0.5 * dgd) + dvl - 0.5 * dcl
        nl = 0.0
        nr = 0.0
        if pl > 0.0:
            nl = max(p[C_CH] * pl**1.5 + p[C_CN] * vpl, 0.0)
        if pr > 0.0:
            nr = max(p[C_CH] * pr**1.5 + p[C_CN] * vpr, 0.0)
        npass = 1
        ql0 = qr0 = 0.0
    else:
        # Rails hold height and roll: vertical and roll balance of the wheelset give Q,
        # including the wheelset's own inertia on the rails' prescribed motion (its vertical
        # acceleration V^2 d2(level)/ds2 and roll acceleration V^2 (d2(cross level)/ds2 / (2
        # b_rail) - lambda/b d2(alignment)/ds2)). Left out: the roll acceleration from the
        # wheelset's own lateral acceleration through the cone, lambda/b y'', the unknown this
        # right-hand side solves for; it moves Q by Ixx lambda/b y'' / (2 b), about 0.2 kN per
        # m/s^2 of wheelset lateral acceleration for the Manchester wheelset.
        share = p[C_SHARE]
        mass = bod[b, 0] * share
        roll_inertia = bod[b, 1] * share
        z_acc = speed * speed * stv[kc, TR_DD_VL]
        roll_acc = speed * speed * (stv[kc, TR_DD_CL] / (2.0 * p[C_BRAIL])
                                    - lam / bb * stv[kc, TR_DD_AL])
        fz = force[6 * b + 2] * share - mass * z_acc
        mx = force[6 * b + 3] * share - roll_inertia * roll_acc
        ql0 = ((2.0 * p[C_QS] - fz) * br - mx) / (bl + br)
        qr0 = ((2.0 * p[C_QS] - fz) * bl + mx) / (bl + br)
        nl = ql0 / cos_l
        nr = qr0 / cos_r
        npass = 2
    fxl = fyl = mzl = fxr = fyr = mzr = 0.0
    yyl = yyr = 0.0
    for _ in range(npass):
        fxl = -p[C_F11] * xil
        fxr = -p[C_F11] * xir
        if law == LAW_VJ:
            fyl = -p[C_F22] * xiy
            fyr = -p[C_F22] * xiy
            mzl = 0.0
            mzr = 0.0
        else:
            fyl = -p[C_F22] * xiy - p[C_F23] * spl
            fyr = -p[C_F22] * xiy - p[C_F23] * spr
            mzl = p[C_F23] * xiy - p[C_F33] * spl
            mzr = p[C_F23] * xiy - p[C_F33] * spr
        if law != LAW_LINEAR:
            el = johnson_vermeulen_factor(math.sqrt(fxl * fxl + fyl * fyl), nl, p[C_MU])
            er = johnson_vermeulen_factor(math.sqrt(fxr * fxr + fyr * fyr), nr, p[C_MU])
            fxl *= el
            fyl *= el
            mzl *= el
            fxr *= er
            fyr *= er
            mzr *= er
        yyl = fyl + ffl
        yyr = fyr + ffr
        if grav:
            yyl -= nl * sin_l
            yyr += nr * sin_r
        if mode != CM_ELASTIC:
            # Roll balance of the wheelset with the lateral forces at rail level.
            mlat = (rl * yyl + rr * yyr) / (bl + br)
            nl = (ql0 - mlat) / cos_l
            nr = (qr0 + mlat) / cos_r
    ql = nl * cos_l
    qr = nr * cos_r
    _apply(force, b, 0, px, bl, -rl, fxl)
    _apply(force, b, 1, px, bl, -rl, yyl)
    _apply(force, b, 2, px, bl, -rl, ql - p[C_QS])
    _apply(force, b, 0, px, -br, -rr, fxr)
    _apply(force, b, 1, px, -br, -rr, yyr)
    _apply(force, b, 2, px, -br, -rr, qr - p[C_QS])
    force[6 * b + 5] += mzl + mzr
    if record:
        _record_contact(cout[c], yyl, yyr, ql, qr, fxl, fxr, fyl, fyr, mzl, mzr, xil, xir, xiy,
                        xiy, spl, spr, nl, nr, yl, yr)
    return yabs


@njit(cache=True, inline="always")
def _body_motion(t, x, speed, m, full, fullv, stv):
    """Track rows at every station (``stv``) and all six coordinates of every body with their
    rates (``full``, ``fullv``) from the independent DOFs (kinematic map ``tmap``) and the
    prescribed track motion (``pmap``) [m, rad, m/s, rad/s]."""
    _body_motion_of(t, x, speed, m.ndof, m.tmap, m.pmap, m.bst, m.stoff, m.trk, m.start,
                    m.step, m.trows, full, fullv, stv)


@njit(cache=True, _nrt=False)
def _body_motion_of(t, x, speed, ndof, tmap, pmap, bst, stoff, trk, start, step, trows, full,
                    fullv, stv):
    """:func:`_body_motion` on the model's arrays."""
    for k in range(full.shape[0]):
        full[k] = 0.0
        fullv[k] = 0.0
    _stations(t, speed, stoff, trk, start, step, trows, stv)
    for r in range(tmap.shape[0]):
        fi = int(tmap[r, 0])
        j = int(tmap[r, 1])
        full[fi] += tmap[r, 2] * x[j]
        fullv[fi] += tmap[r, 2] * x[ndof + j]
    for r in range(pmap.shape[0]):
        fi = int(pmap[r, 0])
        row = int(pmap[r, 1])
        k = bst[fi // 6]
        full[fi] += pmap[r, 2] * stv[k, row]
        fullv[fi] += pmap[r, 2] * speed * stv[k, row + TR_DERIV_SHIFT]


@njit(cache=True, inline="always")
def rhs(t, x, speed, m, dx, cout, eout, record, work):
    """Right-hand side dx/dt of the assembled model ``m`` (a :data:`KernelModel`) at time t [s]
    and state x [SI]; fills ``cout`` (n_contacts, 2, N_CONTACT_OUT) and ``eout`` (n_elements,
    2: force, deflection) when ``record`` is True.

    Returns the largest |lateral displacement of a wheel relative to its rail| [m].

    The work is done by :func:`_rhs_of` on the model's arrays handed on one by one, in one
    basic block here, so that the reference counts of the arrays taken out of the tuple pair
    up and are pruned; inside, no reference counting at all (module docstring, "Reference
    counts").
    """
    return _rhs_of(t, x, speed, m.ndof, m.bod, m.tmap, m.pmap, m.minv, m.eli, m.elf, m.ftab,
                   m.ftab_n, m.coi, m.cof, m.stoff, m.bst, m.eidx, m.ecoef, m.etps, m.etpr,
                   m.etpc, m.etvs, m.etvr, m.etvc, m.ctab, m.ctg, m.trk, m.start, m.step,
                   m.ktab, m.ctl_i, m.ctl_f, m.trows, dx, cout, eout, record, work)


@njit(cache=True, _nrt=False)
def _rhs_of(t, x, speed, ndof, bod, tmap, pmap, minv, eli, elf, ftab, ftab_n, coi, cof, stoff,
            bst, eidx, ecoef, etps, etpr, etpc, etvs, etvr, etvc, ctab, ctg, trk, start, step,
            ktab, ctl_i, ctl_f, trows, dx, cout, eout, record, work):
    """:func:`rhs` on the model's arrays."""
    nb = bod.shape[0]
    nst = stoff.shape[0]
    full = work[0 : 6 * nb]
    fullv = work[6 * nb : 12 * nb]
    force = work[12 * nb : 18 * nb]
    o1 = 18 * nb
    mc = work[o1 + 24 : o1 + 36]
    gen = work[o1 + 36 : o1 + 36 + ndof]
    o2 = o1 + 36 + ndof
    stv = work[o2 : o2 + nst * N_TRACK_ROWS].reshape((nst, N_TRACK_ROWS))
    stage = work[o2 + nst * N_TRACK_ROWS :]
    for k in range(6 * nb):
        force[k] = 0.0
    _body_motion_of(t, x, speed, ndof, tmap, pmap, bst, stoff, trk, start, step, trows, full,
                    fullv, stv)
    v2 = speed * speed
    for b in range(nb):
        k = bst[b]
        kap = stv[k, TR_KAPPA]
        cc = stv[k, TR_COSCANT]
        sc = stv[k, TR_SINCANT]
        mass = bod[b, 0]
        o = 6 * b
        force[o + 1] += mass * (-v2 * kap * cc - GRAVITY * sc)
        force[o + 2] += mass * (v2 * kap * sc - GRAVITY * (cc - 1.0))
        force[o + 3] -= bod[b, 1] * v2 * stv[k, TR_DDCANT]
        force[o + 5] -= bod[b, 3] * v2 * stv[k, TR_DKAPPA]
    nint = x.shape[0] - 2 * ndof
    for k in range(nint):
        dx[2 * ndof + k] = 0.0
    _element_forces(eli, elf, ftab, ftab_n, ndof, eidx, ecoef, etps, etpr, etpc, etvs, etvr,
                    etvc, x, speed, full, fullv, stv, force, dx, eout, record, ctl_i, ctl_f,
                    stage)
    ymax = 0.0
    for c in range(coi.shape[0]):
        ymax = max(ymax, _wheel_rail_contact(coi, cof, bod, bst, ctab, ctg, ktab, c, speed,
                                             full, fullv, stv, force, mc, cout, record))
    for j in range(ndof):
        gen[j] = 0.0
    for r in range(tmap.shape[0]):
        gen[int(tmap[r, 1])] += tmap[r, 3] * force[int(tmap[r, 0])]
    # minv is packed (Topology.arrays): rows [0, ndof) the dense inverse mass matrix, then
    # a CSR copy (row ndof + 1 pointers, ndof + 2 values, ndof + 3 column indices).
    for j in range(ndof):
        dx[j] = x[ndof + j]
        a = 0.0
        for k in range(int(minv[ndof + 1, j]), int(minv[ndof + 1, j + 1])):
            a += minv[ndof + 2, k] * gen[int(minv[ndof + 3, k])]
        dx[ndof + j] = a
    return ymax


@njit(cache=True)
def rhs_call(t, x, speed, m, dx, cout, eout, record, work):
    """:func:`rhs` as a compiled function of its own (it is inlined where it is called), for
    callers with several call sites: the adaptive integrator, the Jacobian, Python."""
    return rhs(t, x, speed, m, dx, cout, eout, record, work)


@njit(cache=True, inline="always")
def _accelerometers(t, x, dx, speed, m, out, fa, fu):
    """Specific force at body points in the body frame, minus the static 1 g vertical [m/s^2].

    ``fa``, ``fu`` are scratch arrays of 6 n_bodies (overwritten): the integrators call this
    at every step, where two allocations cost as much as the rest of the function. (Inlined
    and the arrays handed on one by one: a call that passes the whole model tuple copies every
    array's descriptor, about a microsecond per step.)
    """
    _accelerometers_of(t, x, dx, speed, m.bod, m.tmap, m.trk, m.ndof, m.acc, m.start, m.step,
                       out, fa, fu)


@njit(cache=True, _nrt=False)
def _accelerometers_of(t, x, dx, speed, bod, tmap, trk, ndof, acc, start, step, out, fa, fu):
    """:func:`_accelerometers` on the model's arrays."""
    n = trk.shape[1]
    for k in range(fa.shape[0]):
        fa[k] = 0.0
        fu[k] = 0.0
    for r in range(tmap.shape[0]):
        fi = int(tmap[r, 0])
        fa[fi] += tmap[r, 2] * dx[ndof + int(tmap[r, 1])]
        fu[fi] += tmap[r, 2] * x[int(tmap[r, 1])]
    v2 = speed * speed
    for a in range(acc.shape[0]):
        b = int(acc[a, 0])
        px, py, pz = acc[a, 1], acc[a, 2], acc[a, 3]
        o = 6 * b
        i, w = _locate(start, step, n, speed * t + bod[b, 4])
        kap = _val(trk, TR_KAPPA, i, w)
        cant = _val(trk, TR_CANT, i, w)
        ay_p = -v2 * kap * math.cos(cant) - GRAVITY * math.sin(cant)
        az_p = v2 * kap * math.sin(cant) - GRAVITY * (math.cos(cant) - 1.0)
        # The track frame's own angular accelerations (yaw V^2 dkappa/ds in transitions, roll
        # V^2 d2(cant)/ds2 on cant ramps) act at the point's lever arms, as the right-hand side's
        # pseudo-moments do on the body.
        yaw_acc = v2 * _val(trk, TR_DKAPPA, i, w)
        roll_acc = v2 * _val(trk, TR_DDCANT, i, w)
        ax = fa[o] + fa[o + 4] * pz - (fa[o + 5] + yaw_acc) * py
        ay = fa[o + 1] + (fa[o + 5] + yaw_acc) * px - (fa[o + 3] + roll_acc) * pz - ay_p
        az = fa[o + 2] + (fa[o + 3] + roll_acc) * py - fa[o + 4] * px - az_p
        out[a, 0] = ax - GRAVITY * fu[o + 4]
        out[a, 1] = ay + GRAVITY * fu[o + 3]
        out[a, 2] = az


@njit(cache=True)
def work_size(nb, ndof, nst):
    """Length of the kernel's scratch array. Its last ``1 + 2 N_DAMPER_STATES`` entries are the
    stage slot (:func:`stage_slot`): the RK4 stage's time minus the step start [s], which
    :func:`integrate` sets before each right-hand side (0 elsewhere), then the controlled
    dampers' scratch."""
    return stage_slot(nb, ndof, nst) + 1 + 2 * N_DAMPER_STATES


@njit(cache=True)
def stage_slot(nb, ndof, nst):
    """Index of the stage time offset in the kernel's scratch array (:func:`work_size`)."""
    return 18 * nb + 36 + ndof + nst * N_TRACK_ROWS


@njit(cache=True)
def _work(m):
    return np.zeros(work_size(m.bod.shape[0], m.ndof, m.stoff.shape[0]))


#: Half length of the anti-alias filter in output periods, and its cut-off as a fraction of the
#: output rate: a Hann-windowed sinc at the integration rate, -6 dB at 0.45 f_out, flat to
#: about 0.33 f_out and below -40 dB from about 0.58 f_out, so content up to 0.42 f_out (84 Hz
#: at 200 Hz output, the comfort weightings' range) is clear of folded content.
ANTIALIAS_HALF_PERIODS = 8
ANTIALIAS_CUTOFF = 0.45


@njit(cache=True)
def antialias_weights(decim):
    """Weights of the zero-phase anti-alias filter for outputs every ``decim`` steps [1].

    Length ``2 ANTIALIAS_HALF_PERIODS decim + 1`` at the integration rate, centred on the
    output sample, summing to one; ``[1.0]`` when every step is stored (nothing to alias).
    """
    if decim <= 1:
        return np.ones(1)
    half = ANTIALIAS_HALF_PERIODS * decim
    w = np.empty(2 * half + 1)
    fc = ANTIALIAS_CUTOFF / decim  # cycles per integration step
    total = 0.0
    for j in range(-half, half + 1):
        u = 2.0 * fc * j
        sinc = 1.0 if j == 0 else math.sin(math.pi * u) / (math.pi * u)
        w[j + half] = sinc * (0.5 + 0.5 * math.cos(math.pi * j / (half + 1)))
        total += w[j + half]
    for j in range(w.size):
        w[j] /= total
    return w


@njit(cache=True, nogil=True)
def integrate(x0, t0, h, nsteps, decim, speed, m, ylimit, lift_distance, progress):
    """Fixed-step RK4 from t0 [s] with step h [s]; store every ``decim``-th step.

    ``progress[0]`` is set to the simulated time [s] after every step: the kernel runs without
    the interpreter lock (``nogil``), so a progress thread of the caller can read it while the
    run goes on (one store per step; the bar's rate and ETA are honest).

    The right-hand side has one call site (a stage loop), where it is inlined: one compiled
    copy, and the model's arrays stay in this function's frame. The recorded evaluation at the
    new state (stage 4) is the next step's first stage (the same state and time), so recording
    costs no extra evaluation. When outputs are decimated (``decim`` > 1) every step is
    recorded and the stored contact, accelerometer and element outputs (what the comfort,
    safety and wear metrics read) are the zero-phase anti-alias filter
    (:func:`antialias_weights`) of their step values around the output instant, so no metric
    sees content folded down from above the output Nyquist frequency. The states are stored
    as sampled (exact, they restart runs and feed the wear post-processor; displacements carry
    little content near the output Nyquist frequency). With ``decim`` = 1 every stored value
    is the step value itself.

    A wheel of an elastic real-profile contact that runs ``lift_distance`` [m] without contact
    (normal force zero at every step, checked on the unfiltered step values) stops the run with
    ``ST_LIFT``.

    Returns (time, states, contact outputs, accelerometers, element outputs (force,
    deflection), status, stop time, n stored).
    """
    ns = x0.shape[0]
    nout = nsteps // decim + 1
    nc = m.coi.shape[0]
    times = np.zeros(nout)
    states = np.zeros((nout, ns))
    couts = np.zeros((nout, nc, 2, N_CONTACT_OUT))
    accs = np.zeros((nout, m.acc.shape[0], 3))
    eouts = np.zeros((nout, m.eli.shape[0], 2))
    x = x0.copy()
    stages = np.empty((4, ns))
    xt = np.empty(ns)
    cwork = np.zeros((nc, 2, N_CONTACT_OUT))
    ework = np.zeros((m.eli.shape[0], 2))
    work = _work(m)
    tau_slot = stage_slot(m.bod.shape[0], m.ndof, m.stoff.shape[0])
    status = ST_OK
    t = t0
    stored = 0
    k1_current = False
    cscr = np.zeros(N_SIGNALS + N_DAMPER_STATES)
    weights = antialias_weights(decim)
    half = weights.size // 2
    wsum = np.zeros(nout)
    acc_now = np.zeros((m.acc.shape[0], 3))
    lifted = np.zeros((nc, 2))  # distance run without contact by each wheel [m]
    fa = np.zeros(6 * m.bod.shape[0])
    fu = np.zeros(6 * m.bod.shape[0])
    # Flat views of the filtered outputs and of one step's values: the filter accumulation runs
    # over contiguous rows (same additions in the same order as element by element).
    ncq = nc * 2 * N_CONTACT_OUT
    naq = m.acc.shape[0] * 3
    neq = m.eli.shape[0] * 2
    cflat = couts.reshape((nout, ncq))
    aflat = accs.reshape((nout, naq))
    eflat = eouts.reshape((nout, neq))
    cwflat = cwork.reshape(ncq)
    anflat = acc_now.reshape(naq)
    ewflat = ework.reshape(neq)
    # Flags as run-time booleans, not literals: a literal True/False argument makes numba
    # compile (and cache) the callee and all it calls once more per value (issue 10 item 2).
    on = ns >= 0
    off = ns < 0
    _control_step(t0, x, np.zeros(ns), h, speed, m, work, cscr, on)
    # the stage and update loops skip the trailing discrete controller states (zero rates)
    nrk = _integrated_count(m, ns)
    for it in range(nsteps + 1):
        # Stages 0-3 of the step from t, then (stage 4) the update and, on an output step, the
        # recorded evaluation at the new state. Step 0 is the initial sample only.
        stop = False
        for stage in range(0 if it > 0 else 4, 5):
            if stage == 0:
                if k1_current:
                    continue
                tt = t
                for k in range(ns):
                    xt[k] = x[k]
            elif stage < 3:
                tt = t + 0.5 * h
                for k in range(nrk):
                    xt[k] = x[k] + 0.5 * h * stages[stage - 1, k]
            elif stage == 3:
                tt = t + h
                for k in range(nrk):
                    xt[k] = x[k] + h * stages[2, k]
            else:
                if it > 0:
                    bad = False
                    for k in range(nrk):
                        x[k] += h / 6.0 * (stages[0, k] + 2.0 * stages[1, k]
                                           + 2.0 * stages[2, k] + stages[3, k])
                        if not math.isfinite(x[k]):
                            bad = True
                    t = t0 + it * h
                    progress[0] = t
                    k1_current = False
                    if bad:
                        status = ST_NAN
                        stop = True
                        break
                    if m.ctl_i.shape[0] > 0:
                        # (a call with the model tuple costs ~1 us even when it returns
                        # at once: only models with controllers make it)
                        _control_step(t, x, stages[3], h, speed, m, work, cscr, off)
                    if decim == 1 and it % decim != 0:
                        break
                tt = t
                for k in range(ns):
                    xt[k] = x[k]
            record = stage == 4
            # the controlled dampers advance their step-start states to the stage time
            # (0 at the step start and at the recorded evaluation, where they are current)
            work[tau_slot] = 0.5 * h if stage == 1 or stage == 2 else (h if stage == 3 else 0.0)
            ymax = rhs(tt, xt, speed, m, stages[stage % 4], cwork, ework, record, work)
            if record:
                k1_current = True
                if decim == 1:
                    _accelerometers(t, x, stages[0], speed, m, accs[stored], fa, fu)
                    times[stored] = t
                    states[stored] = x
                    couts[stored] = cwork
                    eouts[stored] = ework
                    stored += 1
                else:
                    _accelerometers(t, x, stages[0], speed, m, acc_now, fa, fu)
                    # This step's values enter every output whose filter window covers it.
                    k_lo = max(0, (it - half + decim - 1) // decim)
                    k_hi = min(nout - 1, (it + half) // decim)
                    for kk in range(k_lo, k_hi + 1):
                        w = weights[it - kk * decim + half]
                        wsum[kk] += w
                        for q in range(ncq):
                            cflat[kk, q] += w * cwflat[q]
                        for q in range(naq):
                            aflat[kk, q] += w * anflat[q]
                        for q in range(neq):
                            eflat[kk, q] += w * ewflat[q]
                    if it % decim == 0:
                        times[it // decim] = t
                        states[it // decim] = x
                        stored = it // decim + 1
                if ymax > ylimit:
                    status = ST_PENETRATION if ymax == math.inf else ST_LATERAL
                    stop = True
                if it > 0:
                    for c in range(nc):
                        if m.coi[c, 1] != CM_ELASTIC_TABLE:
                            continue
                        for side in range(2):
                            if cwork[c, side, O_N] <= 0.0:
                                lifted[c, side] += speed * h
                                if lifted[c, side] >= lift_distance:
                                    status = ST_LIFT
                                    stop = True
                            else:
                                lifted[c, side] = 0.0
        if stop:
            break
    if decim > 1:
        # Windows cut by the start or the stop of the run: weights renormalised.
        for kk in range(stored):
            if wsum[kk] > 0.0:
                scale = 1.0 / wsum[kk]
                couts[kk] *= scale
                accs[kk] *= scale
                eouts[kk] *= scale
    return times, states, couts, accs, eouts, status, t, stored


@njit(cache=True)
def jacobian(t, x, speed, m, eps):
    """Central-difference Jacobian of the right-hand side at state x [1/s and 1/s^2]."""
    ns = x.shape[0]
    jac = np.zeros((ns, ns))
    fp = np.empty(ns)
    fm = np.empty(ns)
    cdum = np.zeros((m.coi.shape[0], 2, N_CONTACT_OUT))
    ework = np.zeros((m.eli.shape[0], 2))
    xp = x.copy()
    work = _work(m)
    off = ns < 0  # a run-time False: a literal one compiles rhs_call a second time
    for k in range(ns):
        xp[k] = x[k] + eps
        rhs_call(t, xp, speed, m, fp, cdum, ework, off, work)
        xp[k] = x[k] - eps
        rhs_call(t, xp, speed, m, fm, cdum, ework, off, work)
        xp[k] = x[k]
        for r in range(ns):
            jac[r, k] = (fp[r] - fm[r]) / (2.0 * eps)
    return jac


@njit(cache=True, nogil=True)
def integrate_batch(x0, t0, h, nsteps, decim, speed, m, ylimit, lift_distance, progress):
    """Run a batch of designs of one topology; the :data:`PER_DESIGN_FIELDS` of ``m`` carry a
    leading design axis, all else is shared. ``progress[0]`` is the current design's simulated
    time [s], ``progress[1]`` the number of designs finished.

    Returns stacked outputs of :func:`integrate` and per-design status, stop time, n stored.
    """
    nd = m.bod.shape[0]
    ns = x0.shape[0]
    nout = nsteps // decim + 1
    nc = m.coi.shape[0]
    times = np.zeros((nd, nout))
    states = np.zeros((nd, nout, ns))
    couts = np.zeros((nd, nout, nc, 2, N_CONTACT_OUT))
    accs = np.zeros((nd, nout, m.acc.shape[0], 3))
    eouts = np.zeros((nd, nout, m.eli.shape[0], 2))
    status = np.zeros(nd, dtype=np.int64)
    tstop = np.zeros(nd)
    stored = np.zeros(nd, dtype=np.int64)
    for d in range(nd):
        ti, st, co, ac, eo, s_, t_, n_ = integrate(x0, t0, h, nsteps, decim, speed, _design(m, d),
                                               ylimit, lift_distance, progress)
        progress[1] = d + 1
        times[d] = ti
        states[d] = st
        couts[d] = co
        accs[d] = ac
        eouts[d] = eo
        status[d] = s_
        tstop[d] = t_
        stored[d] = n_
    return times, states, couts, accs, eouts, status, tstop, stored


# Dormand-Prince 5(4) tableau.
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0
_A64, _A65 = 49.0 / 176.0, -5103.0 / 18656.0
_B1, _B3, _B4 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0
_B5, _B6 = -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4 = 71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0
_E5, _E6, _E7 = -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0


@njit(cache=True, nogil=True)
def integrate_dopri5(x0, t0, duration, dt_out, h0, rtol, atol, speed, m, ylimit, progress):
    """Adaptive Dormand-Prince 5(4) with error control; outputs every ``dt_out`` by cubic
    Hermite interpolation between accepted steps (contact outputs evaluated at the
    interpolated state). Steps never exceed ``dt_out``. Returns as :func:`integrate`, plus the
    number of right-hand-side evaluations. ``progress[0]``: simulated time [s] after every
    accepted step, as in :func:`integrate`.
    """
    ns = x0.shape[0]
    nout = int(round(duration / dt_out)) + 1
    nc = m.coi.shape[0]
    times = np.zeros(nout)
    states = np.zeros((nout, ns))
    couts = np.zeros((nout, nc, 2, N_CONTACT_OUT))
    accs = np.zeros((nout, m.acc.shape[0], 3))
    eouts = np.zeros((nout, m.eli.shape[0], 2))
    work = _work(m)
    cdum = np.zeros((nc, 2, N_CONTACT_OUT))
    cwork = np.zeros((nc, 2, N_CONTACT_OUT))
    ework = np.zeros((m.eli.shape[0], 2))
    k1 = np.empty(ns)
    k2 = np.empty(ns)
    k3 = np.empty(ns)
    k4 = np.empty(ns)
    k5 = np.empty(ns)
    k6 = np.empty(ns)
    k7 = np.empty(ns)
    xt = np.empty(ns)
    xn = np.empty(ns)
    xo = np.empty(ns)
    fo = np.empty(ns)
    fa = np.zeros(6 * m.bod.shape[0])
    fu = np.zeros(6 * m.bod.shape[0])
    on = ns >= 0  # run-time flags (literal ones compile rhs_call once per value)
    off = ns < 0

    def f(t, x, out, cout, record):
        return rhs_call(t, x, speed, m, out, cout, ework, record, work)

    x = x0.copy()
    t = t0
    tend = t0 + duration
    h = min(h0, dt_out)
    nfev = 1
    f(t, x, k1, cwork, on)
    _accelerometers(t, x, k1, speed, m, accs[0], fa, fu)
    times[0] = t
    states[0] = x
    couts[0] = cwork
    eouts[0] = ework
    stored = 1
    status = ST_OK
    while stored < nout:
        if t + h > tend:
            h = tend - t
        for i in range(ns):
            xt[i] = x[i] + h * _A21 * k1[i]
        f(t + 0.2 * h, xt, k2, cdum, off)
        for i in range(ns):
            xt[i] = x[i] + h * (_A31 * k1[i] + _A32 * k2[i])
        f(t + 0.3 * h, xt, k3, cdum, off)
        for i in range(ns):
            xt[i] = x[i] + h * (_A41 * k1[i] + _A42 * k2[i] + _A43 * k3[i])
        f(t + 0.8 * h, xt, k4, cdum, off)
        for i in range(ns):
            xt[i] = x[i] + h * (_A51 * k1[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
        f(t + 8.0 / 9.0 * h, xt, k5, cdum, off)
        for i in range(ns):
            xt[i] = x[i] + h * (_A61 * k1[i] + _A62 * k2[i] + _A63 * k3[i] + _A64 * k4[i]
                                + _A65 * k5[i])
        f(t + h, xt, k6, cdum, off)
        for i in range(ns):
            xn[i] = x[i] + h * (_B1 * k1[i] + _B3 * k3[i] + _B4 * k4[i] + _B5 * k5[i]
                                + _B6 * k6[i])
        ymax = f(t + h, xn, k7, cdum, off)
        nfev += 6
        err = 0.0
        finite = True
        for i in range(ns):
            e = h * (_E1 * k1[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i]
                     + _E7 * k7[i])
            sc = atol + rtol * max(abs(x[i]), abs(xn[i]))
            err += (e / sc) ** 2
            if not math.isfinite(xn[i]):
                finite = False
        err = math.sqrt(err / ns)
        if not finite or not math.isfinite(err):
            if h < 1e-9:
                status = ST_NAN
                break
            h *= 0.25
            continue
        if err > 1.0:
            h *= max(0.2, 0.9 * err ** -0.2)
            if h < 1e-12:
                status = ST_NAN
                break
            continue
        # Accepted: emit the outputs inside (t, t + h] by cubic Hermite interpolation.
        tn = t + h
        while stored < nout and t0 + stored * dt_out <= tn + 1e-12 * dt_out:
            to = t0 + stored * dt_out
            th = (to - t) / h
            for i in range(ns):
                xo[i] = ((1.0 - th) * x[i] + th * xn[i] + th * (th - 1.0) * (
                    (1.0 - 2.0 * th) * (xn[i] - x[i]) + (th - 1.0) * h * k1[i]
                    + th * h * k7[i]))
            f(to, xo, fo, cwork, on)
            nfev += 1
            _accelerometers(to, xo, fo, speed, m, accs[stored], fa, fu)
            times[stored] = to
            states[stored] = xo
            couts[stored] = cwork
            eouts[stored] = ework
            stored += 1
        for i in range(ns):
            x[i] = xn[i]
            k1[i] = k7[i]
        t = tn
        progress[0] = t
        if ymax > ylimit:
            status = ST_PENETRATION if ymax == math.inf else ST_LATERAL
            break
        fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err ** -0.2))
        h = min(h * fac, dt_out)
        if t >= tend - 1e-12 * dt_out:
            break
    return times, states, couts, accs, eouts, status, t, stored, nfev


@njit(cache=True, _nrt=False)
def _axis_acceleration(fa, b, px, py, pz, axis):
    """Acceleration of a body point along axis 0-5 from the full-coordinate accelerations
    [m/s^2 or rad/s^2] (rigid-body terms; the track frame's own acceleration is left out, as a
    body-mounted accelerometer integrated for the controller would not see it either)."""
    if b < 0:
        return 0.0
    o = 6 * b
    if axis == 0:
        return fa[o] + fa[o + 4] * pz - fa[o + 5] * py
    if axis == 1:
        return fa[o + 1] + fa[o + 5] * px - fa[o + 3] * pz
    if axis == 2:
        return fa[o + 2] + fa[o + 3] * py - fa[o + 4] * px
    return fa[o + axis]


@njit(cache=True)
def _integrated_count(m, ns):
    """Number of leading states the RK4 stages and update must carry [1].

    The controller and sensor states (``E_MR_DAMPER``) are discrete: :func:`_control_step`
    sets them once per step and their rates are zero, so x + h k leaves them unchanged. When
    they form the tail of the state vector (as ``Topology.controlled_damper`` appends them)
    the loops stop before that tail: for model A with eight dampers they were 256 of its 308
    states. ``xt`` still receives them with the full copies at the step start (stage 0 and
    the recorded evaluation, which follows :func:`_control_step`).
    """
    ctl_i, smap_i = m.ctl_i, m.smap_i
    ndof = m.ndof
    if ctl_i.shape[0] == 0:
        return ns
    discrete = np.zeros(ns, dtype=np.bool_)
    for c in range(ctl_i.shape[0]):
        o = 2 * ndof + ctl_i[c, CT_STATE]
        for k in range(N_CTL_STATES):
            discrete[o + k] = True
    for r in range(smap_i.shape[0]):
        o = 2 * ndof + smap_i[r, SM_STATE]
        for k in range(N_SENSOR_HEADER + int(m.smap_f[r, SN_DELAY_STEPS])):
            discrete[o + k] = True
    n = ns
    while n > 2 * ndof and discrete[n - 1]:
        n -= 1
    return n


@njit(cache=True, _nrt=False)
def _control_step(t, x, xdot, h, speed, m, work, scratch, first):
    """Per-step update of the controlled (``E_MR_DAMPER``) elements, after the RK4 update.

    At the end of a step (state ``x`` at time t [s]; ``xdot`` the last RK4 stage's derivative,
    whose velocity rows give the accelerations at t) each controller (1) advances its damper
    states over the step just taken along the actual stroke at its two ends with the command
    held over it (:func:`bogie_cli.control.dampers.damper_advance`, sub-stepped, so the stiff
    Bouc-Wen states stay stable), (2) samples its signals through its sensors, (3) evaluates
    its law: the command held over the next step, and (4) stores the stroke and its rate (the
    start of the next step's stage strokes), the damper force and the absorbed power.
    With ``first`` (before the first step) it only samples and sets the damper states at rest
    for the initial command. Writes into the controller states of ``x``; their rates are zero,
    and each RK4 stage advances a copy of the damper states from the step start to its own
    time along its own stroke (:func:`bogie_cli.control.dampers.damper_stage_force`).
    """
    ctl_i = m.ctl_i
    nctl = ctl_i.shape[0]
    if nctl == 0:
        return
    ndof = m.ndof
    bod = m.bod
    nb = bod.shape[0]
    nst = m.stoff.shape[0]
    tmap = m.tmap
    full = work[0 : 6 * nb]
    fullv = work[6 * nb : 12 * nb]
    fa = work[12 * nb : 18 * nb]
    o2 = 18 * nb + 36 + ndof
    stv = work[o2 : o2 + nst * N_TRACK_ROWS].reshape((nst, N_TRACK_ROWS))
    for k in range(6 * nb):
        fa[k] = 0.0
    _body_motion(t, x, speed, m, full, fullv, stv)
    for r in range(tmap.shape[0]):
        fa[int(tmap[r, 0])] += tmap[r, 2] * xdot[ndof + int(tmap[r, 1])]
    bst = m.bst
    eli, elf, eidx, ecoef = m.eli, m.elf, m.eidx, m.ecoef
    smap_i, smap_f, ctl_f = m.smap_i, m.smap_f, m.ctl_f
    signals = scratch[0:N_SIGNALS]
    mid = scratch[N_SIGNALS : N_SIGNALS + N_DAMPER_STATES]
    for c in range(nctl):
        e = ctl_i[c, CT_ELEMENT]
        d = 0.0
        dd = 0.0
        for k in range(eidx[e, EL_FULL_TERMS]):
            d += ecoef[e, k] * full[eidx[e, k]]
            dd += ecoef[e, k] * fullv[eidx[e, k]]
        for k in range(eidx[e, EL_FULL_TERMS + 1]):
            d += m.etpc[e, k] * stv[m.etps[e, k], m.etpr[e, k]]
        for k in range(eidx[e, EL_FULL_TERMS + 2]):
            dd += speed * m.etvc[e, k] * stv[m.etvs[e, k], m.etvr[e, k]]
        o = 2 * ndof + ctl_i[c, CT_STATE]
        model = ctl_i[c, CT_DAMPER]
        p = ctl_f[c]
        st = x[o : o + N_DAMPER_STATES]
        if not first:
            damper_advance(model, p, st, x[o + CS_STROKE], x[o + CS_RATE], d, dd,
                           x[o + CS_COMMAND], h, mid)
        for i in range(N_SIGNALS):
            signals[i] = 0.0
        axis = eli[e, 3]
        r0 = ctl_i[c, CT_SMAP]
        for r in range(r0, r0 + ctl_i[c, CT_NSMAP]):
            src = smap_i[r, SM_SOURCE]
            q = smap_i[r, SM_QUANTITY]
            value = 0.0
            if src == SRC_ELEMENT:
                value = d if q == 0 else dd
            else:
                if src == SRC_BODY:
                    b = smap_i[r, SM_BODY]
                    px, py, pz = 0.0, 0.0, 0.0
                    stp = bst[b] if b >= 0 else 0
                elif src == SRC_POINT_I:
                    b = eli[e, 1]
                    px, py, pz = elf[e, 0], elf[e, 1], elf[e, 2]
                    stp = eli[e, 5]
                else:
                    b = eli[e, 2]
                    px, py, pz = elf[e, 3], elf[e, 4], elf[e, 5]
                    stp = eli[e, 6]
                if b >= 0:
                    if q == 2:
                        value = _axis_acceleration(fa, b, px, py, pz, axis)
                    else:
                        u, ud = _axis_motion(full, fullv, b, px, py, pz, bod, bst[b], stp, stv,
                                             speed, axis)
                        value = u if q == 0 else ud
            so = 2 * ndof + smap_i[r, SM_STATE]
            ns = N_SENSOR_HEADER + int(smap_f[r, SN_DELAY_STEPS])
            signals[smap_i[r, SM_SIGNAL]] = sensor_measure(smap_f[r], x[so : so + ns], value, h)
        cmd = command(ctl_i[c, CT_LAW], p[CTL_LAW : CTL_LAW + N_LAW_PARAMS], signals)
        if first:
            damper_initial_states(model, p, cmd, st)
        x[o + CS_STROKE] = d
        x[o + CS_RATE] = dd
        x[o + CS_COMMAND] = cmd
        f = damper_force(model, p, st, d, dd)
        x[o + CS_FORCE] = f
        x[o + CS_POWER] = f * dd
