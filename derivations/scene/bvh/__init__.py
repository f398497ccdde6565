"""A bounding-volume hierarchy over the spheres: its build, and the closest hit through it."""
