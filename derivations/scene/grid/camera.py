"""A scene's last camera: the direction grid and sphere table of a query from one origin, taken again by the next
query from that origin whose rays the grid covers, so that its O(M) passes run once per camera, not per query."""

from typing import NamedTuple

import numpy as np

from .. import route as routes
from ..sphere_test import COLUMNS, TABLE_BLOCK
from . import build as grid_build
from .frame import LEAST_U, LEAST_V, MOST_U, MOST_V, view_pass, view_pass32


class Camera(NamedTuple):
    """What a query from one origin built: its key (dtype, origin's bytes), the grid over its rays' directions and
    the sphere table of that origin (``camera_table``)."""

    key: tuple
    grid: object
    table: object


def covers(grid, d, check=None):
    """Whether every ray of d lies in the view the grid's cells cover, by the view pass a build of d's dtype takes
    (it vouches for every ray within SPREAD of w; float32: with ‖d‖² within [2⁻⁹⁶, 2⁹⁶]); ``check(d)``, when
    given, is called first unless that pass vouches for every ray."""
    if d.dtype == np.float32:
        view, vouched = view_pass32(np.ascontiguousarray(d).reshape(-1), grid.frame)
    else:
        if check is not None:
            check(d)
        view, vouched = view_pass(d, grid.frame)
    if not vouched:
        if d.dtype == np.float32 and check is not None:
            check(d)
        return False
    frame = grid.frame
    return bool(view[0] >= frame[LEAST_U] and view[1] >= frame[LEAST_V] and view[2] <= frame[MOST_U]
                and view[3] <= frame[MOST_V])


def camera_table(kernel, o, centers, radii, rays, table=None):
    """The sphere table of the shared origin o (1, 3) for a query of ``rays`` rays through a grid, by the scene
    ``kernel``: ``table`` where it is given and serves (a full one always does), else a new one; empty where the
    query's rows are made where a ray needs them (route.lazy_table)."""
    if routes.lazy_table(rays, centers.shape[0]):
        return table if table is not None else np.empty((0, COLUMNS), kernel.module.W)
    if table is not None and table.shape[0]:
        return table
    small = centers.shape[0] <= TABLE_BLOCK
    return (kernel.module.camera_table_block if small else kernel.module.camera_table)(o, centers, radii)


def camera_of(last, kernel, o, d, centers, radii, check=None):
    """The Camera of a query from the one origin o (1, 3) through the scene ``kernel`` (robust, of the query's
    dtype), or None where it takes no grid: ``last`` (a scene's last Camera, or None) where it is this origin's and
    dtype's and its grid covers d, else a new one (grid/build.py). d is checked by ``check`` there, or vouched
    for."""
    key = (d.dtype.str, o.tobytes())
    if last is not None and last.key == key:
        if covers(last.grid, d, check):
            return Camera(key, last.grid, camera_table(kernel, o, centers, radii, len(d), last.table))
        check = None  # d is checked, or its view pass vouched for every ray's length
    grid = grid_build.build(o[0], d, centers, radii, check=check)
    return None if grid is None else Camera(key, grid, camera_table(kernel, o, centers, radii, len(d)))
