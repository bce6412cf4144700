"""lmc — loss-minimizing current control for IPM synchronous motors.

After Lee, Nam et al., "A Lookup Table Based Loss Minimizing Control for FCEV Permanent
Magnet Synchronous Motors" (JEET 2009). SI units throughout: currents are peak dq
amplitudes (A), speeds mechanical rpm, torques N·m, voltages V, losses W. ``poles`` is the
number of poles, not pole pairs.

>>> import lmc
>>> m = lmc.Motor.paper()
>>> op = m.optimal_current(100.0, 3000.0)            # N·m, rpm (vdc defaults to m.vdc)
>>> tab = lmc.Table.generate(m)
>>> r = tab.lookup(100.0, 3000.0, 210.0)              # the firmware's per-tick path
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _lmc
from ._lmc import (
    FLAG_CURRENT_LIMITED,
    FLAG_DERATED,
    FLAG_FALLBACK,
    FLAG_SPEED_BEYOND_TABLE,
    FLAG_SPEED_INVALID,
    FLAG_TORQUE_INVALID,
    FLAG_UNREACHABLE,
    FLAG_VDC_INVALID,
    FLAG_VOLTAGE_LIMITED,
    LossBreakdown,
    Lookup,
    Motor,
    OperatingPoint,
    PARAMETERS,
    SIMULATE_KEYS,
    Table,
    flag_names,
    simulate,
)

__version__ = _lmc.__version__

REGIONS = tuple(_lmc.REGIONS)
"""Names of the ``region_code`` values of :class:`OperatingPoints`."""


@dataclass(frozen=True)
class OperatingPoints:
    """Vectorised result of :meth:`Motor.optimal_currents` (arrays of the broadcast shape)."""

    id: np.ndarray
    """d current (A)."""
    iq: np.ndarray
    """q current (A)."""
    torque_nm: np.ndarray
    """Torque achieved (N·m)."""
    loss_w: np.ndarray
    """Total loss (W)."""
    copper_w: np.ndarray
    """Copper loss (W)."""
    iron_w: np.ndarray
    """Iron loss (W)."""
    stray_w: np.ndarray
    """Stray loss (W)."""
    voltage_v: np.ndarray
    """Peak phase voltage (V)."""
    current_a: np.ndarray
    """Peak current (A)."""
    feasible: np.ndarray
    """False where the request was beyond the envelope and derated."""
    region_code: np.ndarray
    """Active limits as an index into :data:`REGIONS`."""


@dataclass(frozen=True)
class Lookups:
    """Vectorised result of :meth:`Table.lookup_many` (float32 arrays, flags uint16)."""

    id: np.ndarray
    iq: np.ndarray
    torque_nm: np.ndarray
    flags: np.ndarray


def _broadcast(dtype, *arrays):
    arrs = np.broadcast_arrays(*[np.asarray(a, dtype=dtype) for a in arrays])
    shape = arrs[0].shape
    return shape, [np.ascontiguousarray(a, dtype=dtype).ravel() for a in arrs]


def _optimal_currents(self: Motor, torque_nm, speed_rpm, vdc=None) -> OperatingPoints:
    """Vectorised :meth:`Motor.optimal_current`: arrays (or scalars) broadcast like numpy.

    Runs in parallel without the GIL. Raises ``ValueError`` naming the first bad element
    (non-finite input, vdc <= 0, |speed| > rpm_max).
    """
    shape, (t, s, v) = _broadcast(np.float64, torque_nm, speed_rpm, self.vdc if vdc is None else vdc)
    d = self._optimal_currents(t, s, v)
    return OperatingPoints(**{k: np.asarray(a).reshape(shape) for k, a in d.items()})


def _max_torques(self: Motor, speed_rpm, vdc=None) -> np.ndarray:
    """Vectorised :meth:`Motor.max_torque` (N·m)."""
    shape, (s, v) = _broadcast(np.float64, speed_rpm, self.vdc if vdc is None else vdc)
    return np.asarray(self._max_torques(s, v)).reshape(shape)


def _losses(self: Motor, id, iq, speed_rpm) -> np.ndarray:
    """Vectorised total loss (W) at currents (A) and speeds (rpm)."""
    shape, (a, b, s) = _broadcast(np.float64, id, iq, speed_rpm)
    return np.asarray(self._losses(a, b, s)).reshape(shape)


def _loss_slope(self: Motor, torque_nm: float, speed_rpm: float, id) -> np.ndarray:
    """dP/did along the torque curve (W/A) at d currents ``id`` (A): zero at the optimum."""
    a = np.ascontiguousarray(np.asarray(id, dtype=np.float64))
    return np.asarray(self._loss_slope(float(torque_nm), float(speed_rpm), a.ravel())).reshape(a.shape)


def _lookup_many(self: Table, torque_nm, speed_rpm, vdc) -> Lookups:
    """Vectorised :meth:`Table.lookup` (float32, broadcasting, GIL released). Never raises
    for bad values: they are saturated and flagged as on the firmware path."""
    shape, (t, s, v) = _broadcast(np.float32, torque_nm, speed_rpm, vdc)
    a, b, c, f = self._lookup_many(t, s, v)
    return Lookups(*(np.asarray(x).reshape(shape) for x in (a, b, c, f)))


def read_mcap(path) -> dict:
    """Read an lmc-sim MCAP log into numpy arrays: ``{topic: {"t_s": ..., field: ...}}``.

    Needs the ``mcap`` package (``pip install lmc[sim]``); messages are JSON.
    """
    import json

    from mcap.reader import make_reader

    cols: dict = {}
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages():
            d = cols.setdefault(channel.topic, {"t_s": []})
            d["t_s"].append(message.log_time * 1e-9)
            for k, v in json.loads(message.data).items():
                d.setdefault(k, []).append(v)
    return {topic: {k: np.asarray(v) for k, v in d.items()} for topic, d in cols.items()}


from .fluxmap import FluxMap, motor_from_flux_map  # noqa: E402
from .sweeps import Design, design_family, savings, sweep  # noqa: E402  (pandas etc. load on use)

Motor.from_flux_map = staticmethod(motor_from_flux_map)
Motor.optimal_currents = _optimal_currents
Motor.max_torques = _max_torques
Motor.losses = _losses
Motor.loss_slope = _loss_slope
Table.lookup_many = _lookup_many

__all__ = [
    "Design",
    "FluxMap",
    "PARAMETERS",
    "SIMULATE_KEYS",
    "FLAG_CURRENT_LIMITED",
    "FLAG_DERATED",
    "FLAG_FALLBACK",
    "FLAG_SPEED_BEYOND_TABLE",
    "FLAG_SPEED_INVALID",
    "FLAG_TORQUE_INVALID",
    "FLAG_UNREACHABLE",
    "FLAG_VDC_INVALID",
    "FLAG_VOLTAGE_LIMITED",
    "REGIONS",
    "LossBreakdown",
    "Lookup",
    "Lookups",
    "Motor",
    "OperatingPoint",
    "OperatingPoints",
    "Table",
    "design_family",
    "flag_names",
    "read_mcap",
    "savings",
    "simulate",
    "sweep",
]
