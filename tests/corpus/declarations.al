% declarations.al: the forms of the declarations, matrices, line continuation and the
% assignment operators; every value is worked by hand in tests/test_own_corpus.py
CONSTANTS GRAV = 9.81, SIDE = 2
CONSTANTS UP+, DOWN-, PLAIN
CONSTANTS K{3}, R{2:3}, CC{1:2, 1:2}, E{2,3}
VARIABLES S, DRIFT'
VARIABLE H''
MOTIONVARIABLES Q{2}
VARIABLES P{2}'
SPECIFIED STEER = S*T + 3*S^2
IMAGINARY J
COMPLEX ON
AREA = SIDE^2 + K1*K2 - GRAV
MODULUS = (3 + 4*J)*(3 - 4*J)
TOTAL = K1 + K2&
 + K3 + R2 + R3&
 + CC12*CC21
M = [1, 2; 3, 4]
MI = INV(M)
DM = DET(M)
TM = TRACE(M*M)
MT = TRANSPOSE(M) + M
M[2, 1] = 7
COL = [5; 6]
COL[2] = 8
ROW = ROWS(M, 2)
PIECE = ELEMENT(M, 2, 1)
COUNT = 2*SIDE
COUNT += 3
COUNT := COUNT*2
CORNERS = E11 + E23
ROOTUP = SQRT(UP^2)
SIZEDOWN = ABS(DOWN)
WRITTEN = EXPLICIT(STEER)
RATES = H'' + DRIFT' + P2' + Q1
