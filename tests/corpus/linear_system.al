% linear_system.al: two linear equations, solved numerically by CODE ALGEBRAIC
VARIABLES X, Y
CONSTANTS A, B, C, D, F, G
EQ[1] = A*X + B*Y - F
EQ[2] = C*X + D*Y - G
INPUT A=2, B=1, C=1, D=3, F=5, G=10
CODE ALGEBRAIC(EQ, X, Y) linear_system.c
