% kinematics.al: vectors, inertia and mass functions on a rigid box and two particles;
% every value is worked by hand in tests/test_own_corpus.py
NEWTONIAN N
FRAMES F
BODIES BOX
POINT O
PARTICLES P1, P2
CONSTANTS LX, LY, LZ, MB, MA, MP
VARIABLES Q, S
MOTIONVARIABLES U{3}
SIMPROT(N, F, N3>, Q)
DEGREES OFF
SIMPROT(F, BOX, 1, PI/2)
W_F_N> = S*N3>
ANGVEL(F, N)
MASS BOX = MB, P1 = MA, P2 = MP
INERTIA BOX, LX, LY, LZ
P_O_BOXO> = 2*F1>
P_O_P1> = 3*F2>
P_O_P2> = -F1>
CENTER> = CM(O)
SOME> = CM(O, P1, P2)
TOTALM = MASS()
PAIRM = MASS(P1, P2)
IO>> = INERTIA(O, P2)
VE> = 3*F1> + 4*F2>
LEN = MAG(VE>)
DIRECTION> = UNITVEC(VE>)
PROJ = DOT(VE>, N1>)
VN> = EXPRESS(VE>, N)
ROT> = DT(Q*F1>, N)
V_P1_N> = U1*F1> + U2*F2> + Q*U3*F3>
PART> = PARTIALS(V_P1_N>, U3)
SIDEWAYS> = CROSS(VE>, F3>)
FRAMES G
G_F = [0, -1, 0; 1, 0, 0; 0, 0, 1]
VG> = EXPRESS(VE>, G)
ONES> = VECTOR(F, [1; 2; 3])
SPREAD>> = 2*F1>*F1> + 3*F2>*F2> + F1>*F2>
SM = MATRIX(F, SPREAD>>)
UNIT>> = EXPRESS(1>>, F)
IP1>> = I_P1_O>>
IBOX>> = EXPRESS(I_BOX_O>>, BOX)
V_O_N> = 0>
V_BOXO_N> = DT(P_O_BOXO>, N)
A2PTS(N, F, O, P2)
FORCE(O/P1, Q*F1>)
FORCE(P2, 5*N2>)
TORQUE_BOX> = S*N3>
POINTS PO{2}
PARTICLES PT{2}
BODIES RB{2}
MASS PT1 = MA, PT2 = MA
BOTH = MASS(PT1, PT2)
FG = G_F
VW> = Q*F1> + S*F2>
DVQ> = D(VW>, Q, N)
DTF> = DT(VW>, F)
MQ = DT([Q, S^2])
VARIABLES Z
Z = 2*Q
VZ> = EXPLICIT(Z*F1>)
TINY = 0.5E-10 + 2.5E3
