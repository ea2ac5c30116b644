% algebra.al: the algebra functions on small expressions, each worked by hand in
% tests/test_own_corpus.py
VARIABLES X, Y, W
CONSTANTS A, B, C
W = X + 1
SQ = (X - 3*Y)^2
EXPAND(SQ)
DIFF = FACTOR(A*X^2 - A*Y^2, X)
DX = D(X^3*Y + A*X, X)
JAC = D([X*Y; X + Y^2], [X, Y])
TE = TAYLOR(EXP(X), 0:3, X=0)
TC = TAYLOR(COS(X + Y), 2:2, X=0, Y=0)
VAL = EVALUATE(A*X^2 + B*Y, X=2, Y=A)
EW = EVALUATE(W*Y, Y=2)
RW = REPLACE(W*Y, Y=2)
XW = EXPLICIT(W^2)
PC = POLYNOMIAL([1, -5, 6], X)
PT = POLYNOMIAL(X^3 + 2*X^2 - X + 7, X, 1)
RP = ROOTS(PC, X, 2)
RC = ROOTS([1; 0; -4])
LIN = A*X + B*Y + 5
CX = COEF(LIN, X)
CM = COEF([A*X + B*Y; 2*X - Y], [X, Y])
EX = EXCLUDE(LIN, X)
IN = INCLUDE(LIN, X)
AR = ARRANGE(X^2 + A*X + B*X + C, 2, X)
EQ[1] = X + Y - A
EQ[2] = X - Y - B
SOLVE(EQ, X, Y)
SX = RHS(X)
SY = RHS(Y)
MS = EVALUATE([A, B; B, A], A=2, B=1)
EIG(MS, VALS, VECS)
EV = EIG([4, 0; 0, -1])
NUMS = ABS(-2) + INT(-2.7) + ROUND(2.6)
SIGNS = SIGN(-5) + CEIL(1.2) + FLOOR(-1.2)
LOGS = LOG10(1000) + SQR(3) + FACTORIAL(4)
DG = DIAGMAT(3, 2)
DR = DIAGMAT(2, 3, 1)
BIG = [1, 2, 3; 4, 5, 6; 7, 8, 9]
PICK = COLS(BIG, 1, 3)
SPAN = ROWS(BIG, 2:3)
NCOL = COLS(BIG)
