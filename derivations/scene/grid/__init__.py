"""A grid over a camera's directions: its frame and cells, its build, the closest hit through it ray by ray and
cell by cell, and the kept camera."""
