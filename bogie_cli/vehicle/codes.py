"""Integer codes and column indices shared by the topology builder and the compiled kernel."""

# Track rows of the kernel's ``trk`` array.
TR_KAPPA, TR_CANT, TR_AL, TR_VL, TR_CL, TR_GD = 0, 1, 2, 3, 4, 5
TR_HEADING, TR_LATERAL, TR_DKAPPA, TR_DCANT, TR_DDCANT = 6, 7, 8, 9, 10
TR_DERIV_SHIFT = 9  # row of d/ds of irregularity row r (2..5) is r + 9 (11..14)
TR_COSCANT, TR_SINCANT = 15, 16  # cos and sin of the cant angle (no trigonometry per step)
N_TRACK_ROWS = 17

# Force element types.
E_TRANSLATIONAL = 1  # linear spring k and damper c in parallel along axis 0-2
E_ROTATIONAL = 2  # linear torsional spring/damper about axis 3-5
E_TABLE = 3  # symmetric piecewise-linear force table (e.g. bump stop) + damper along axis 0-2
E_SERIAL = 4  # spring k in series with damper c (one internal state: damper stroke)

# Contact modes, laws and flags.
CM_RIGID, CM_ELASTIC, CM_TABLE = 0, 1, 2
LAW_LINEAR, LAW_SHE, LAW_VJ = 0, 1, 2
FLAG_GRAVITY, FLAG_SPIN = 1, 2

# Contact parameter columns.
C_R0, C_LAM, C_B, C_F11, C_F22, C_F23, C_F33, C_MU = 0, 1, 2, 3, 4, 5, 6, 7
C_CLEAR, C_KFL, C_QS, C_CH, C_DELTA0, C_PX, C_BRAIL, C_SHARE = 8, 9, 10, 11, 12, 13, 14, 15
C_SCONE, C_CCONE = 16, 17  # sin and cos of the cone angle atan(lambda)
C_CN = 18  # normal contact damping of the elastic law [N s/m]
N_CONTACT_PARAMS = 19

# Contact output columns, per contact and side.
O_Y, O_Q, O_FX, O_FY, O_MZ, O_XIX, O_XIY, O_SPIN, O_N, O_YREL = range(10)
N_CONTACT_OUT = 10

# Status codes of a run.
ST_OK, ST_NAN, ST_LATERAL = 0, 1, 2
