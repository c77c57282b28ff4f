"""Layer 6, design studies: the `grid` of link dimensions, one geometry's `rows` (its certified
largest cube), the resumable `journal`, the `sweep` over back-ends (serial, processes, Dask) and
the `evolution` of the link dimensions."""
