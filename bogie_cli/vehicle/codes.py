"""Integer codes and column indices shared by the topology builder and the compiled kernel."""

# Track rows of the kernel's ``trk`` array.
TR_KAPPA, TR_CANT, TR_AL, TR_VL, TR_CL, TR_GD = 0, 1, 2, 3, 4, 5
TR_HEADING, TR_LATERAL, TR_DKAPPA, TR_DCANT, TR_DDCANT = 6, 7, 8, 9, 10
TR_DERIV_SHIFT = 9  # row of d/ds of irregularity row r (2..5) is r + 9 (11..14)
TR_COSCANT, TR_SINCANT = 15, 16  # cos and sin of the cant angle (no trigonometry per step)
TR_DD_AL, TR_DD_VL, TR_DD_CL = 17, 18, 19  # d2/ds2 of alignment, level, cross level [1/m]
N_TRACK_ROWS = 20

# Force element types.
E_TRANSLATIONAL = 1  # linear spring k and damper c in parallel along axis 0-2
E_ROTATIONAL = 2  # linear torsional spring/damper about axis 3-5
E_TABLE = 3  # symmetric piecewise-linear force table (e.g. bump stop) + damper along axis 0-2
E_SERIAL = 4  # spring k in series with damper c (one internal state: damper stroke)
E_CONSTANT = 5  # constant force (column of the stiffness) on body i along the axis, e.g. a payload
E_MR_DAMPER = 6  # semi-active damper with a control law (aux: its row in the controller table)

# Element axis code of an element acting along a given unit direction (Topology.directions).
AXIS_LINE = 6
# Widths of the element linear maps: full-coordinate terms (3 per axis and end) and track-row
# terms (5 per axis and end); eidx columns EL_FULL_TERMS + 0..2 hold the live counts.
EL_FULL_TERMS = 18
EL_TRACK_TERMS = 30

# Contact modes, laws and flags.
CM_RIGID, CM_ELASTIC, CM_TABLE = 0, 1, 2
CM_ELASTIC_TABLE = 3  # real-profile table, Hertzian normal contact per wheel (models B, C)
LAW_LINEAR, LAW_SHE, LAW_VJ = 0, 1, 2
LAW_POLACH = 3  # Polach (2000) saturation of the contact's own Kalker coefficients
FLAG_GRAVITY, FLAG_SPIN = 1, 2
FLAG_ROLL_RATE = 4  # rail-held wheelset: r0 times the roll rate in the lateral creepage
FLAG_STATIC_CREEP = 8  # elastic table contact: Kalker coefficients of the static-load ellipse

# Contact parameter columns.
C_R0, C_LAM, C_B, C_F11, C_F22, C_F23, C_F33, C_MU = 0, 1, 2, 3, 4, 5, 6, 7
C_CLEAR, C_KFL, C_QS, C_CH, C_DELTA0, C_PX, C_BRAIL, C_SHARE = 8, 9, 10, 11, 12, 13, 14, 15
C_SCONE, C_CCONE = 16, 17  # sin and cos of the cone angle atan(lambda)
C_CN = 18  # normal contact damping of the elastic law [N s/m]
# Real-profile elastic contact (CM_ELASTIC_TABLE): material and Polach parameters.
C_G, C_NU = 19, 20  # combined shear modulus [Pa], Poisson's ratio [1]
C_KA, C_KS, C_PA, C_PB = 21, 22, 23, 24  # Polach kA, kS [1], falling friction A [1], B [s/m]
C_DMAX = 25  # largest normal approach the table describes; deeper stops the run [m]
N_CONTACT_PARAMS = 26

# Rows of the kernel's contact table ``ctab`` (per lateral grid point of ``ctg``).
CT_R_L, CT_R_R, CT_D_L, CT_D_R, CT_Y_L, CT_Y_R, CT_ROLL, CT_Z = range(8)
CT_H_L, CT_H_R = 8, 9  # contact height lines z_r + y_c phi_r of the rigid solution [m]
CT_K_L, CT_K_R = 10, 11  # Hertz constant K of N = K delta^1.5 [N/m^1.5]
CT_A_L, CT_A_R, CT_B_L, CT_B_R = 12, 13, 14, 15  # semi-axes a, b at 1 N (scale N^(1/3)) [m]
CT_C11_L, CT_C11_R, CT_C22_L, CT_C22_R = 16, 17, 18, 19  # Kalker coefficients [1]
CT_C23_L, CT_C23_R, CT_C33_L, CT_C33_R = 20, 21, 22, 23
# Second contact branch of each wheel (contact.table ``second_*``): the branch's height line
# z_r + y_c2 phi_r - g2 (where the wheel point at y_c2 touches) [m]; the approach range W2 =
# ridge - g2 over which its interpenetration region stays separate from the main one [m]
# (0 where there is no branch); then its radius, angle, lateral position, Hertz constant,
# semi-axes and Kalker coefficients, as rows 0-5 and 10-23 of the main contact.
CT2_H_L, CT2_H_R, CT2_W_L, CT2_W_R = 24, 25, 26, 27
CT2_R_L, CT2_R_R, CT2_D_L, CT2_D_R, CT2_Y_L, CT2_Y_R = 28, 29, 30, 31, 32, 33
CT2_K_L, CT2_K_R, CT2_A_L, CT2_A_R, CT2_B_L, CT2_B_R = 34, 35, 36, 37, 38, 39
CT2_C11_L, CT2_C11_R, CT2_C22_L, CT2_C22_R = 40, 41, 42, 43
CT2_C23_L, CT2_C23_R, CT2_C33_L, CT2_C33_R = 44, 45, 46, 47
#: Offset of a second-branch row from the first of its pair (left), per side: row + side.
CT2_SIDE = 1
N_CT_ROWS = 48

# Contact output columns, per contact and side.
O_Y, O_Q, O_FX, O_FY, O_MZ, O_XIX, O_XIY, O_SPIN, O_N, O_YREL = range(10)
O_APPROACH = 10  # normal approach (penetration) of the elastic contact [m]
# Two-point contact (elastic table contact): the second patch's normal force [N]; the
# flange patch (the steeper of the wheel's carrying patches, the only one where a single
# patch carries the wheel): its normal force [N], lateral and vertical forces Y, Q [N],
# contact angle [rad] and longitudinal creep force [N].
O_N2, O_FL_N, O_FL_Y, O_FL_Q, O_FL_ANGLE, O_FL_FX = 11, 12, 13, 14, 15, 16
# The second patch's creep forces in its contact plane [N], spin moment about its normal
# [N m] and creepages [1, 1, 1/m] (0 where it carries no load), for its share of the wear
# number T gamma (thesis Eq. 14).
O2_FX, O2_FY, O2_MZ, O2_XIX, O2_XIY, O2_SPIN = 17, 18, 19, 20, 21, 22
N_CONTACT_OUT = 23

# Status codes of a run.
ST_OK, ST_NAN, ST_LATERAL = 0, 1, 2
ST_PENETRATION = 3  # a wheel sank deeper into the rail than the contact table can describe
ST_LIFT = 4  # a wheel of an elastic contact ran without contact over the lift distance
