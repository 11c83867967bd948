"""The face model: norms, the AND-OR graph, seeded sampling, landmarks and action units."""
