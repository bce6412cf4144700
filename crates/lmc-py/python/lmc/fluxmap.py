"""Flux maps of saturated machines: read, write and import them, and make an
:class:`lmc.Motor` of one (``lmc.Motor.from_flux_map(fm, **constants)``).

Conventions as everywhere in lmc: peak dq amplitudes, d axis on the magnet, SI units. Grids are
iq-major: ``psi_d_wb[j, i]`` is the value at ``(id_a[i], iq_a[j])``.

Importers use the other tools' own packages as optional extras: ``from_femagtools`` needs
``femagtools`` (``pip install lmc[femag]``), ``from_syre`` needs ``scipy`` (``lmc[syre]``);
``from_motulator`` reads its ``.npz`` with numpy alone (its ``.mat`` with scipy). Measured maps
that are clouds of points rather than full grids (``from_scattered``, and ``from_csv`` /
``from_motulator`` when their points do not form a grid) are resampled with scipy
(``lmc[measured]``) by the method stated in ``lmc._resample``.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from ._extras import require

LOSS_COLUMNS = ("p_hyst_w", "p_eddy_w", "p_magnet_w")


def _write_atomic(path: str, text: str) -> None:
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".fluxmap.", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _number(x) -> str:
    """A CSV number: 15 significant digits, so arithmetic noise in the last bit
    (``767.4110000000001``) is not written and every decimal of up to 15 digits reads back
    exactly."""
    return f"{float(x):.15g}"


def _load_arrays(path, required: tuple, optional: tuple = ()) -> dict:
    """The named arrays of an ``.npz`` (numpy) or ``.mat`` (scipy) file; a missing required
    one is a ``ValueError`` naming it and the keys the file has."""
    path = os.fspath(path)
    if path.lower().endswith(".mat"):
        loadmat = require("scipy.io", "FluxMap.from_motulator (.mat)", extra="measured").loadmat
        z = {k: v for k, v in loadmat(path, squeeze_me=True).items() if not k.startswith("__")}
    else:
        with np.load(path) as f:
            z = {k: f[k] for k in f.files}
    missing = [k for k in required if k not in z]
    if missing:
        raise ValueError(f"{path}: missing {', '.join(f'`{k}`' for k in missing)} (the file has {', '.join(sorted(z)) or 'no arrays'})")
    return {k: np.asarray(z[k]) for k in (*required, *optional) if k in z}


@dataclass(repr=False)
class FluxMap:
    """ψd, ψq (and optionally the FEA torque and the iron-loss maps) on a rectangular grid."""

    id_a: np.ndarray
    iq_a: np.ndarray
    psi_d_wb: np.ndarray
    psi_q_wb: np.ndarray
    torque_nm: Optional[np.ndarray] = None
    losses_w: dict = field(default_factory=dict)  # p_hyst_w, p_eddy_w, p_magnet_w (iq-major grids)
    loss_ref_rpm: Optional[float] = None
    #: Cells outside the measured points' hull, extended linearly (``from_scattered``);
    #: ``None``: every cell was measured.
    extrapolated: Optional[np.ndarray] = None

    def __post_init__(self):
        self.id_a = np.asarray(self.id_a, dtype=float)
        self.iq_a = np.asarray(self.iq_a, dtype=float)
        shape = (self.iq_a.size, self.id_a.size)
        for name in ("psi_d_wb", "psi_q_wb"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != shape:
                raise ValueError(f"`{name}` has shape {v.shape}, the grid (iq, id) needs {shape}")
            setattr(self, name, v)
        if self.torque_nm is not None:
            self.torque_nm = np.asarray(self.torque_nm, dtype=float).reshape(shape)
        unknown = set(self.losses_w) - set(LOSS_COLUMNS)
        if unknown:
            raise ValueError(f"losses_w takes any of {LOSS_COLUMNS} (got {sorted(unknown)}); a missing one is zero loss")
        self.losses_w = {k: np.asarray(v, dtype=float).reshape(shape) for k, v in self.losses_w.items()}
        if self.extrapolated is not None:
            self.extrapolated = np.asarray(self.extrapolated, dtype=bool).reshape(shape)

    def __repr__(self) -> str:
        """A summary: the grid, the ranges, the optional columns (not every array)."""
        def span(a, unit):
            return f"{np.min(a):.4g}..{np.max(a):.4g} {unit}"

        extra = (["torque_nm"] if self.torque_nm is not None else []) + list(self.losses_w)
        at = f" at {self.loss_ref_rpm:g} rpm" if self.loss_ref_rpm is not None and self.losses_w else ""
        ext = f", {100 * np.mean(self.extrapolated):.1f} % extrapolated" if self.extrapolated is not None else ""
        return (
            f"FluxMap({self.id_a.size} x {self.iq_a.size} grid, id {span(self.id_a, 'A')}, "
            f"iq {span(self.iq_a, 'A')}, psi_d {span(self.psi_d_wb, 'Wb')}, psi_q {span(self.psi_q_wb, 'Wb')}"
            + (f", with {', '.join(extra)}{at}" if extra else "") + ext + ")"
        )

    # --- CSV -------------------------------------------------------------------------------
    def to_csv(self, path: Optional[str] = None) -> str:
        """The map as lmc's flux-map CSV text; written to ``path`` (whole or not at all) if given."""
        cols = ["id_a", "iq_a", "psi_d_wb", "psi_q_wb"]
        if self.torque_nm is not None:
            cols.append("torque_nm")
        losses = [k for k in LOSS_COLUMNS if k in self.losses_w]
        cols += losses
        if self.extrapolated is not None:
            cols.append("extrapolated")
        lines = [",".join(cols)]
        for j, iq in enumerate(self.iq_a):
            for i, id in enumerate(self.id_a):
                v = [id, iq, self.psi_d_wb[j, i], self.psi_q_wb[j, i]]
                if self.torque_nm is not None:
                    v.append(self.torque_nm[j, i])
                v += [self.losses_w[k][j, i] for k in losses]
                if self.extrapolated is not None:
                    v.append(1.0 if self.extrapolated[j, i] else 0.0)
                lines.append(",".join(_number(x) for x in v))
        text = "\n".join(lines) + "\n"
        if path is not None:
            _write_atomic(os.fspath(path), text)
        return text

    @classmethod
    def from_csv(cls, path, *, step_a: Optional[float] = None) -> "FluxMap":
        """Read lmc's flux-map CSV, or a bench's CSV of measured points with the same columns
        (``id_a, iq_a, psi_d_wb, psi_q_wb[, torque_nm][, loss columns][, extrapolated]``), in
        any row order. Rows that do not form a full grid are resampled (``from_scattered``,
        ``step_a``); an ``extrapolated`` column (1: extended from the measured hull, as
        ``to_csv`` writes a resampled map) is read back into ``extrapolated``."""
        with open(path) as f:
            header = f.readline().strip().split(",")
            rows = np.array([[float(x) for x in line.split(",")] for line in f if line.strip()])
        col = {h: k for k, h in enumerate(header)}
        for c in ("id_a", "iq_a", "psi_d_wb", "psi_q_wb"):
            if c not in col:
                raise ValueError(f"{path}: missing column `{c}`")
        extra = [c for c in ("torque_nm", *LOSS_COLUMNS, "extrapolated") if c in col]
        values = {c: rows[:, col[c]] for c in ("psi_d_wb", "psi_q_wb", *extra)}
        try:
            return cls._from_any_points(rows[:, col["id_a"]], rows[:, col["iq_a"]], values, step_a)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None

    @classmethod
    def _from_any_points(cls, id_a, iq_a, values: dict, step_a: Optional[float] = None) -> "FluxMap":
        """A full grid as it is (``from_points``), anything else resampled (``from_scattered``)."""
        id_a, iq_a = np.ravel(id_a).astype(float), np.ravel(iq_a).astype(float)
        full = id_a.size == np.unique(id_a).size * np.unique(iq_a).size and len(set(zip(id_a, iq_a))) == id_a.size
        if full and step_a is None:
            return cls.from_points(id_a, iq_a, values)
        values = {k: v for k, v in values.items() if k != "extrapolated"}  # resampling says anew
        return cls.from_scattered(id_a, iq_a, values, step_a=step_a)

    @classmethod
    def from_scattered(cls, id_a, iq_a, values: dict, *, step_a: Optional[float] = None, loss_ref_rpm: Optional[float] = None) -> "FluxMap":
        """A map from measured points that need not form a grid (a bench cannot reach every
        current): ``id_a``, ``iq_a`` and each of ``values`` (``psi_d_wb``, ``psi_q_wb``,
        optionally ``torque_nm`` and loss columns) arrays of one length, resampled onto a
        regular grid over their bounding box in steps of ``step_a`` (A; default: the median
        measured spacing) — linear on a Delaunay triangulation inside the points' hull,
        extended linearly from the hull's edge outside it (those cells in ``extrapolated``,
        with a warning of their share). The method: ``lmc._resample``. Needs scipy
        (``lmc[measured]``); too few or collinear points are a ``ValueError``."""
        from ._resample import resample

        for k in ("psi_d_wb", "psi_q_wb"):
            if k not in values:
                raise ValueError(f"missing `{k}`")
        ids, iqs, g, outside = resample(id_a, iq_a, values, step_a)
        losses = {c: g[c] for c in LOSS_COLUMNS if c in g}
        return cls(ids, iqs, g["psi_d_wb"], g["psi_q_wb"], g.get("torque_nm"), losses, loss_ref_rpm, outside)

    def torque_agreement(self, poles: int) -> Optional[dict]:
        """How the torque the fluxes imply, ``1.5·(poles/2)·(ψd·iq − ψq·id)``, compares with the
        map's torque column (a measured or FEA torque): ``{"median_pct", "p95_pct",
        "max_pct", "cells"}`` of ``100·(implied − column)/|column|`` over the measured cells
        where ``|column|`` is at least 5 % of its largest value; ``None`` without a torque
        column. Positive: the fluxes give more torque than was measured (losses and
        harmonics the dq model does not carry make a measured torque a little smaller)."""
        if self.torque_nm is None:
            return None
        D, Q = np.meshgrid(self.id_a, self.iq_a)
        implied = 1.5 * (poles / 2) * (self.psi_d_wb * Q - self.psi_q_wb * D)
        t = self.torque_nm
        use = np.abs(t) >= 0.05 * np.max(np.abs(t))
        if self.extrapolated is not None:
            use &= ~self.extrapolated
        rel = 100 * (implied[use] - t[use]) / t[use]  # > 0: more torque, of either sign
        if rel.size == 0:
            return None
        return {
            "median_pct": float(np.median(rel)),
            "p95_pct": float(np.percentile(np.abs(rel), 95)),
            "max_pct": float(np.max(np.abs(rel))),
            "cells": int(rel.size),
        }

    @classmethod
    def from_points(cls, id_a, iq_a, values: dict, loss_ref_rpm: Optional[float] = None) -> "FluxMap":
        """A map from scattered points of a full rectangular grid, in any order: ``id_a``,
        ``iq_a`` and each of ``values`` (``psi_d_wb``, ``psi_q_wb`` and optionally
        ``torque_nm`` and the loss columns) arrays of one length (or of one shape)."""
        id_a, iq_a = np.ravel(id_a).astype(float), np.ravel(iq_a).astype(float)
        ids, iqs = np.unique(id_a), np.unique(iq_a)
        if id_a.size != ids.size * iqs.size or len({(a, b) for a, b in zip(id_a, iq_a)}) != id_a.size:
            raise ValueError(f"{id_a.size} points do not form a full {ids.size} x {iqs.size} grid")
        i, j = np.searchsorted(ids, id_a), np.searchsorted(iqs, iq_a)

        def grid(v):
            g = np.full((iqs.size, ids.size), np.nan)
            g[j, i] = np.ravel(v)
            return g

        g = {k: grid(v) for k, v in values.items()}
        losses = {c: g[c] for c in LOSS_COLUMNS if c in g}
        fm = cls(ids, iqs, g["psi_d_wb"], g["psi_q_wb"], g.get("torque_nm"), losses, loss_ref_rpm)
        if "extrapolated" in g:
            fm.extrapolated = g["extrapolated"] != 0.0
        return fm

    # --- other tools' files ------------------------------------------------------------------
    @classmethod
    def from_femagtools(cls, path) -> "FluxMap":
        """A FEMAG BATCH/BCH result's ``psidq`` block via femagtools' ``bch.Reader``:
        ψd, ψq, torque and the loss maps (hysteresis and eddy-current loss summed over stator
        yoke, teeth and rotor; magnet loss), with ``loss_ref_rpm`` from the block's speed."""
        bch = require("femagtools.bch", "FluxMap.from_femagtools")

        r = bch.Reader()
        with open(path, encoding="latin1", errors="ignore") as f:
            r.read(f)
        p = r.psidq
        losses = {}
        ref = None
        if "losses" in p:
            lo = p["losses"]
            parts = ("styoke", "stteeth", "rotor")
            losses = {
                "p_hyst_w": sum(np.asarray(lo[f"{k}_hyst"]) for k in parts),
                "p_eddy_w": sum(np.asarray(lo[f"{k}_eddy"]) for k in parts),
                "p_magnet_w": np.asarray(lo["magnet"]),
            }
            ref = float(lo["speed"]) * 60.0  # femagtools' speed is in 1/s
        return cls(p["id"], p["iq"], p["psid"], p["psiq"], p.get("torque"), losses, ref)

    @classmethod
    def from_motulator(cls, path, *, step_a: Optional[float] = None) -> "FluxMap":
        """A flux map as motulator stores its ``MagneticModel`` data, from ``.npz`` (numpy) or
        ``.mat`` (scipy): complex ``i_s_dq`` (A, ``id + 1j·iq``) and ``psi_s_dq`` (Wb,
        ``ψd + 1j·ψq``) and optionally ``tau_M`` (N·m), in either of motulator's layouts — 2-D
        grids (``meshgrid`` with ``indexing="ij"``, d along axis 0, or iq-major) or flat
        columns. Flat columns that do not form a full grid (a measured cloud) are resampled
        as ``from_scattered`` does (``step_a``)."""
        data = _load_arrays(path, ("i_s_dq", "psi_s_dq"), ("tau_M",))
        i = np.asarray(data["i_s_dq"], dtype=complex)
        psi = np.asarray(data["psi_s_dq"], dtype=complex)
        if i.shape != psi.shape:
            raise ValueError(f"{path}: `i_s_dq` has shape {i.shape}, `psi_s_dq` {psi.shape}: they must match")
        tau = data.get("tau_M")
        if tau is not None and np.shape(tau) != i.shape:
            raise ValueError(f"{path}: `tau_M` has shape {np.shape(tau)}, `i_s_dq` {i.shape}: they must match")
        values = {"psi_d_wb": psi.real, "psi_q_wb": psi.imag}
        if tau is not None:
            values["torque_nm"] = np.asarray(tau, dtype=float)
        if i.ndim not in (1, 2):
            raise ValueError(f"{path}: `i_s_dq` must be a 2-D grid or a flat column (got {i.ndim} dimensions)")
        try:
            return cls._from_any_points(i.real, i.imag, values, step_a)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None

    @classmethod
    def from_syre(cls, path, axis_type: Optional[str] = None) -> "FluxMap":
        """SyR-e's ``motorModel.FluxMap_dq`` (fields ``Id``, ``Iq``, ``Fd``, ``Fq`` and
        optionally ``T``: meshgrid matrices in A, Wb, N·m) from a ``.mat`` file, via scipy.

        SyR-e's default axes are "SR" (d on the highest permeance, the magnet along −q):
        such a map is converted to lmc's magnet-on-d axes, ``id = −Iq_SR``, ``iq = Id_SR``,
        ``ψd = −Fq_SR``, ``ψq = Fd_SR`` (as motulator's ``import_syre_data``); a "PM" map is
        taken as it is. ``axis_type`` ("SR" or "PM") overrides the file's
        ``motorModel.data.axisType`` (default "SR", SyR-e's own)."""
        loadmat = require("scipy.io", "FluxMap.from_syre").loadmat

        m = loadmat(path, squeeze_me=True, struct_as_record=False)
        model = m.get("motorModel")
        fm = model.FluxMap_dq if model is not None else m["FluxMap_dq"]
        if axis_type is None:
            data = getattr(model, "data", None)
            axis_type = str(getattr(data, "axisType", "SR"))
        if axis_type not in ("SR", "PM"):
            raise ValueError(f"`axis_type` must be 'SR' or 'PM' (got {axis_type!r})")
        Id, Iq, Fd, Fq = (np.asarray(getattr(fm, k), dtype=float) for k in ("Id", "Iq", "Fd", "Fq"))
        T = getattr(fm, "T", None)
        if axis_type == "SR":
            Id, Iq, Fd, Fq = -Iq, Id, -Fq, Fd
        values = {"psi_d_wb": Fd, "psi_q_wb": Fq}
        if T is not None:
            values["torque_nm"] = np.asarray(T, dtype=float)
        return cls.from_points(Id, Iq, values)

    # --- derived ------------------------------------------------------------------------------
    def incremental_inductances(self):
        """``(L_dd, L_qq)`` (H): ∂ψd/∂id and ∂ψq/∂iq on the grid (numpy gradient)."""
        return (np.gradient(self.psi_d_wb, self.id_a, axis=1), np.gradient(self.psi_q_wb, self.iq_a, axis=0))


__all__ = ["FluxMap", "LOSS_COLUMNS"]
