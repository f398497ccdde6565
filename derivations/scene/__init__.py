"""Closest hits of rays on a scene of spheres: ``Scene``, ``Hits``, the routes a query takes (brute force, BVH,
camera grid) and the one sphere test they share, above the kernels that find the roots."""

from .scene import Hits, Scene

__all__ = ["Hits", "Scene"]
