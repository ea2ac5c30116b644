% nonlinear_system.al: a circle and a line, solved by CODE NONLINEAR from a first guess
VARIABLES X, Y
CONSTANTS RADIUS, SLOPE
EQ[1] = X^2 + Y^2 - RADIUS^2
EQ[2] = Y - SLOPE*X
INPUT RADIUS=2, SLOPE=1
INPUT X = 1, Y = 2
CODE NONLINEAR(EQ, X, Y) nonlinear_system.c
