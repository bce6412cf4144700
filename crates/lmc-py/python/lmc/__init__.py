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
    TemperatureEstimator,
    flag_names,
    simulate,
)

__version__ = _lmc.__version__

REGIONS = tuple(_lmc.REGIONS)
"""Names of the ``region_code`` values of :class:`OperatingPoints`."""


def read_mcap(path, *, progress=None) -> dict:
    """Read an lmc-sim MCAP log into numpy arrays: ``{topic: {"t_s": ..., field: ...}}``.

    Reads natively (no extra needed): the ROS 2 CDR logs lmc-sim writes (a UDDS log at the
    default rate, about 17 MB, reads in well under a second) and the JSON logs of earlier
    releases. ``progress``: ``None`` prints a progress line to stderr for files over 64 MB,
    ``True`` always, ``False`` never; a callable is called as ``progress(done, total)``
    (messages) every 65 536 messages and at the end. Other tools open the same file:
    Foxglove, or ``mcap`` with ``mcap-ros2-support`` (``pip install lmc[sim]``).
    A file that is not an lmc-sim log raises ``ValueError``.
    """
    import os
    import sys

    if progress is None:
        progress = os.path.getsize(path) > 64 << 20
    if progress is True:

        def progress(done, total, _name=os.path.basename(path)):
            share = f"{100 * done / total:3.0f} % of " if total else ""
            print(f"\rread_mcap {_name}: {share}{done:,} messages", end="", file=sys.stderr, flush=True)
            if done == total:
                print(file=sys.stderr)

    return _lmc.read_log(os.fspath(path), progress or None)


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
    "TemperatureEstimator",
    "design_family",
    "flag_names",
    "read_mcap",
    "savings",
    "simulate",
    "sweep",
]
