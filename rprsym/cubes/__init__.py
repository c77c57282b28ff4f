"""Layer 5, singularity-free cubes and boxes: Hooke and Jeeves' `pattern_search` (the paper's), the
max-min `ascent`, the certified largest cube over a joint range (`optimum`), cubes and boxes with
their margins and joint limits (`boxes`), the paper's Examples 1 and 2 every way (`examples`) and
their `comparison` tables."""
