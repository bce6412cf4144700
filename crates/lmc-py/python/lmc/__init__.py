"""lmc — loss-minimizing current control for IPM synchronous motors.

After Lee, Nam et al., "A Lookup Table Based Loss Minimizing Control for FCEV Permanent
Magnet Synchronous Motors" (JEET 2009). SI units throughout: currents are peak dq
amplitudes (A), speeds mechanical rpm, torques N·m, voltages V, losses W. ``poles`` is the
number of poles, not pole pairs.

>>> import lmc
>>> m = lmc.Motor.paper()
>>> op = m.optimal_current(100.0, 3000.0)            # N·m, rpm (vdc defaults to m.vdc)
>>> op.id_a, op.iq_a, op.loss_w                       # A, A, W
>>> tab = lmc.Table.generate(m)
>>> r = tab.lookup(100.0, 3000.0, 210.0)              # the firmware's per-tick path
"""
from __future__ import annotations

import numpy as np

from . import _lmc
from ._lmc import (
    FLAG_CURRENT_LIMITED,
    FLAG_DERATED,
    FLAG_FALLBACK,
    FLAG_TEMPERATURE_CLAMPED,
    FLAG_SPEED_BEYOND_TABLE,
    FLAG_SPEED_INVALID,
    FLAG_TORQUE_INVALID,
    FLAG_UNREACHABLE,
    FLAG_VDC_INVALID,
    FLAG_VOLTAGE_LIMITED,
    FLUX_MAP_PARAMETERS,
    INVERTER_PARAMETERS,
    LossBreakdown,
    Lookup,
    Lookups,
    Motor,
    OperatingPoint,
    OperatingPoints,
    PARAMETERS,
    SIMULATE_KEYS,
    Table,
    flag_names,
    simulate,
)

__version__ = _lmc.__version__

REGIONS = tuple(_lmc.REGIONS)
"""Names of the ``region_code`` values of :class:`OperatingPoints`."""


def read_mcap(path) -> dict:
    """Read an lmc-sim MCAP log into numpy arrays: ``{topic: {"t_s": ..., field: ...}}``.

    Needs the ``mcap`` package (``pip install lmc[sim]``); messages are JSON.
    """
    import json

    from ._extras import require

    make_reader = require("mcap.reader", "lmc.read_mcap").make_reader

    cols: dict = {}
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages():
            d = cols.setdefault(channel.topic, {"t_s": []})
            d["t_s"].append(message.log_time * 1e-9)
            for k, v in json.loads(message.data).items():
                d.setdefault(k, []).append(v)
    return {topic: {k: np.asarray(v) for k, v in d.items()} for topic, d in cols.items()}


from .fluxmap import FluxMap  # noqa: E402
from .sweeps import Design, design_family, savings, sweep  # noqa: E402  (pandas etc. load on use)

__all__ = [
    "Design",
    "FLUX_MAP_PARAMETERS",
    "INVERTER_PARAMETERS",
    "FluxMap",
    "PARAMETERS",
    "SIMULATE_KEYS",
    "FLAG_CURRENT_LIMITED",
    "FLAG_DERATED",
    "FLAG_FALLBACK",
    "FLAG_TEMPERATURE_CLAMPED",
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
