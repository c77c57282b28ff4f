"""Layer 6, the workspace side: the direct-kinematics `images` of a joint-space box and their
components per aspect, their `regular` workspace (largest box and cylinder), the workspace
`singularities` (det A = 0 as a conic in (x, y)), and the `optimize`d center of the paper's future
work."""
