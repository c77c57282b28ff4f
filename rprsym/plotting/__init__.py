"""Layer 7, figures that draw what they are given: figure `files` (checked paths, reproducible
saves), `joint_space` figures (slices, the surface, cubes, landscapes, sweep maps), `workspace`
figures and `motion` figures and animations."""
