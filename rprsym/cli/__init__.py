"""Layer 8, the command line: `main` (exit codes, signals), the `parser`, one module of commands per
layer (`kinematics`, `singular`, `cubes`, `motions`, `studies`), their `tables`, and `derive`, which
runs the derivation scripts of the source checkout."""
