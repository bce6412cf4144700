"""Scattered measured points onto a regular grid, for :meth:`lmc.FluxMap.from_scattered`.

A test bench cannot reach every current (voltage, temperature or torque limits), so a measured
map is a cloud of points, often not on a full grid. The method, stated once here:

1. **Grid**: the measured points' bounding box in steps of ``step_a`` (default: the median
   spacing of the distinct measured ``id`` and ``iq`` values), the box's edges included.
2. **Inside the measured hull**: scipy's ``griddata`` with ``method="linear"`` (a Delaunay
   triangulation of the points, linear on each triangle: it reproduces any plane exactly and
   invents no extremum).
3. **Outside the hull** (grid cells the bench did not cover): each value is extended linearly
   along ``id`` from the two nearest covered cells of its ``iq`` row (rows with fewer than two
   along ``iq`` from their column), the slope the measurement had at its edge; the cells are
   marked in ``FluxMap.extrapolated`` and a warning gives their share. A linear extension keeps
   a flux that increases at the hull's edge increasing, which the map's monotonicity needs.

Too few points (fewer than 3 distinct ``id`` or ``iq`` values, or all on one line) is an error.
"""
from __future__ import annotations

import warnings
from typing import Optional

import numpy as np

from ._extras import require


def _median_step(v: np.ndarray) -> float:
    u = np.unique(v)
    return float(np.median(np.diff(u))) if u.size > 1 else 0.0


def grid_axes(id_a: np.ndarray, iq_a: np.ndarray, step_a: Optional[float]) -> tuple:
    """The grid's ``(ids, iqs)``: the points' bounding box in steps of ``step_a``."""
    for name, v in (("id_a", id_a), ("iq_a", iq_a)):
        if np.unique(v).size < 3:
            raise ValueError(f"a measured cloud needs at least 3 distinct `{name}` values to grid (got {np.unique(v).size})")
    axes = []
    for v in (id_a, iq_a):
        step = float(step_a) if step_a is not None else _median_step(v)
        if not (np.isfinite(step) and step > 0):
            raise ValueError(f"`step_a` must be finite and > 0 (got {step_a!r})")
        lo, hi = float(np.min(v)), float(np.max(v))
        n = int(round((hi - lo) / step)) + 1
        axes.append(np.linspace(lo, hi, max(n, 3)))
    return tuple(axes)


def _extend_rows(g: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Fill each row's NaNs beyond its covered cells by the line through its two nearest
    covered cells (rows with fewer than two stay NaN)."""
    out = g.copy()
    for row in out:
        ok = np.flatnonzero(np.isfinite(row))
        if ok.size < 2:
            continue
        lo, hi = ok[0], ok[-1]
        inner = np.arange(lo, hi + 1)
        gaps = inner[~np.isfinite(row[inner])]
        row[gaps] = np.interp(x[gaps], x[ok], row[ok])
        for end, (a, b) in ((np.arange(lo), (ok[0], ok[1])), (np.arange(hi + 1, row.size), (ok[-2], ok[-1]))):
            slope = (row[b] - row[a]) / (x[b] - x[a])
            row[end] = row[a] + slope * (x[end] - x[a])
    return out


def resample(id_a, iq_a, values: dict, step_a: Optional[float] = None) -> tuple:
    """``(ids, iqs, grids, extrapolated)``: each of ``values`` on the iq-major grid, and the
    boolean grid of the cells outside the measured hull (extended linearly)."""
    griddata = require("scipy.interpolate", "FluxMap.from_scattered", extra="measured").griddata
    id_a, iq_a = np.ravel(id_a).astype(float), np.ravel(iq_a).astype(float)
    ids, iqs = grid_axes(id_a, iq_a, step_a)
    D, Q = np.meshgrid(ids, iqs)
    points = np.column_stack([id_a, iq_a])
    grids, outside = {}, None
    for name, v in values.items():
        try:
            g = griddata(points, np.ravel(v).astype(float), (D, Q), method="linear")
        except Exception as e:  # scipy's QhullError: all points on one line
            raise ValueError(f"the measured points cannot be triangulated (all on one line?): {e}") from None
        if outside is None:
            outside = ~np.isfinite(g)
        g = _extend_rows(g, ids)
        g = _extend_rows(g.T, iqs).T
        if not np.all(np.isfinite(g)):
            raise ValueError("the measured points cover too little of their bounding box to grid (a row and a column without two measured cells)")
        grids[name] = g
    share = float(np.mean(outside))
    if share > 0:
        warnings.warn(
            f"FluxMap.from_scattered: {100 * share:.1f} % of the {ids.size} x {iqs.size} grid lies outside the measured points' hull and was extended linearly from its edge (see FluxMap.extrapolated)",
            UserWarning,
            stacklevel=3,
        )
    return ids, iqs, grids, outside
