"""Layer 0, the core: errors, input checks, output files, angles, plain data, the thread policy, the
chunked evaluation of kernels and the text markup.  It imports nothing else of rprsym."""
