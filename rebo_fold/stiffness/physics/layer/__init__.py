"""The folded spring's model and its layers: mesh, rig, small-strain K, the nonlinear path, force-stroke."""
