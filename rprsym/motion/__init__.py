"""Layer 6, motions: certified `tracking` of an assembly mode along a joint path (its `krawczyk`
steps and the fold `crossings`), the uncertified nearest-root `continuation` that screens and
cross-checks it, non-singular assembly-mode changes (`mode_change`), regular motions between two
poses (`point_to_point`) and waypoint files (`waypoints`)."""
