"""Layer 1, the robot model: the validated geometry (`geometry.Manipulator`) and its TOML files, the
robot bound to the kernels with its length scale and caches (`robot.Robot`), the geometry in ball
arithmetic (`balls`) and the numbers the paper prints (`paper.PAPER`)."""
