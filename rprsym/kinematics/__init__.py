"""Layer 2, kinematics: inverse kinematics, det(A) and aspects (`inverse`), all assembly modes by the
direct kinematics (`direct`), real roots of trigonometric polynomials (`trigpoly`) and the assembly
modes proved in ball arithmetic (`verified`: how many, where, their aspects; cusps as triple roots)."""
