"""Layer 3, the singular set: the complete singular curves of a slice rho1 = const (`tracer`, with
its `function`, `turning` points and `cusps`), the slice's assembly-mode `regions`, a brute-force
`sampling` of it, and the meshed `surface` over a range of rho1."""
