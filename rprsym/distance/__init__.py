"""Layer 4, distances to the singularity surface: the surface `index` of verified singular points,
the paper's `sampled` distance (Eq. (7)), local `contacts` and their gradients, the `exact` distance
with its proof, the weighted `chebyshev` norm's record, and the box `certificates` that prove a
joint-space box free of singularities."""
