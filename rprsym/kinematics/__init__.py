"""Layer 2, kinematics: inverse kinematics, det(A) and aspects (`inverse`), all assembly modes by the
direct kinematics (`direct`), real roots of trigonometric polynomials (`trigpoly`) and the proof that
a joint vector has no assembly mode (`reachability`)."""
