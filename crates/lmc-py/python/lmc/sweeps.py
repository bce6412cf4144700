"""Design sweeps: designs × cycles × strategies × DC-link voltages, locally or on Dask.

``lmc.sweep`` runs :func:`lmc.simulate` once per task and returns one row per task in a
pandas DataFrame. Designs travel as plain text (motor TOML and, for a flux-map motor, its map's
CSV) and are rebuilt where the task runs, so workers need no shared file system; the drive
cycles, the vehicle and the fuel-cell stack are built into the package. With ``out=DIR`` every
finished row is written at once as its own Parquet part (to a temporary name, then renamed:
whole or not at all), named by the row's key, so a rerun with the same ``out`` runs only what
is missing and no row can be there twice.

Needs the ``sweep`` extra (``pip install lmc[sweep]``: Dask ``distributed``, pandas, pyarrow,
tqdm); ``import lmc`` does not.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import socket
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _lmc
from ._extras import require
from ._extras import require as require_module  # `savings` has a `require` argument

#: Keys of the task that identify a row (with the lmc version).
KEY_COLUMNS = ("design_hash", "cycle", "strategy", "vdc", "gear_ratio", "vehicle_hash", "lmc_version")

#: Text columns of a row; every other column is a number.
TEXT_COLUMNS = (
    "design", "design_hash", "cycle", "strategy", "dc_link", "vehicle", "vehicle_hash",
    "status", "error", "lmc_version", "worker", "key",
)

#: The cycles `lmc.simulate` knows.
CYCLES = ("wltc3b", "udds", "hwfet", "us06")

#: The reference strategies.
STRATEGIES = ("lmc", "mtpa", "exact")

#: The ``vdc`` value (and ``dc_link`` column) of the paper's fuel-cell stack.
FUEL_CELL = "fuel-cell"


@dataclass(frozen=True)
class Design:
    """A design as plain text: its name, motor TOML and, for a flux-map motor, the map's CSV.

    ``error`` is set when the design could not even be read (a missing file): its rows then
    carry that error. Build one with :func:`as_design`.
    """

    name: str
    toml: str
    csv: Optional[str] = None
    error: Optional[str] = None
    #: ``(key, value)`` of the motor keys :func:`design_family` varied: a sweep's row has a
    #: column per key (``design_<key>`` for a key that is a row column already, ``vdc``).
    varied: tuple = ()

    def varied_columns(self) -> dict:
        """The varied keys as the sweep row's columns."""
        return {(f"design_{k}" if k in ROW_COLUMNS else k): float(v) for k, v in self.varied}

    @property
    def hash(self) -> str:
        """Content hash (hex, 16 digits) of the TOML and CSV text (or of the error)."""
        h = hashlib.sha256()
        for part in (self.toml, self.csv or "", self.error or ""):
            h.update(part.encode())
            h.update(b"\0")
        return h.hexdigest()[:16]

    def motor(self) -> "_lmc.Motor":
        """The motor (raises what `Motor.from_texts` raises, or the reading error)."""
        if self.error is not None:
            raise ValueError(self.error)
        return _lmc.Motor.from_texts(self.toml, self.csv)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    return json.dumps(str(v))


def params_toml(params: Mapping[str, Any]) -> str:
    """Motor TOML text from a parameter dict (``{"ld": 0.0004, ..., "name": "x"}``); a dict
    value is a table of its own (``{"inverter": {"vce0_v": 1.2}}`` → ``[inverter]``)."""
    flat = "".join(f"{k} = {_toml_value(v)}\n" for k, v in params.items() if not isinstance(v, dict))
    tables = "".join(
        f"\n[{k}]\n" + "".join(f"{kk} = {_toml_value(vv)}\n" for kk, vv in v.items())
        for k, v in params.items()
        if isinstance(v, dict)
    )
    return flat + tables


def _read_design_file(path: Path) -> Design:
    text = path.read_text()
    csv = None
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        flux_map = tomllib.loads(text).get("flux_map")
    except tomllib.TOMLDecodeError:
        flux_map = None  # the worker's parser gives the error with its line
    if isinstance(flux_map, str):
        csv = (path.parent / flux_map).read_text()
    return Design(path.stem, text, csv)


def as_design(obj: Any, index: int = 0) -> Design:
    """A :class:`Design` from a motor file path, an :class:`lmc.Motor`, a parameter dict or a
    ``Design``. Never raises: an unreadable file gives a design whose rows are errors."""
    if isinstance(obj, Design):
        return obj
    if isinstance(obj, _lmc.Motor):
        toml, csv = obj.to_texts()
        return Design(obj.name, toml, csv)
    if isinstance(obj, Mapping):
        params = dict(obj)
        params.setdefault("name", f"design-{index}")
        return Design(str(params["name"]), params_toml(params))
    if isinstance(obj, (str, os.PathLike)):
        path = Path(obj)
        try:
            return _read_design_file(path)
        except (OSError, UnicodeDecodeError) as e:
            return Design(path.stem, "", None, f"{type(e).__name__}: {e}")
    return Design(f"design-{index}", "", None, f"TypeError: not a design: {type(obj).__name__}")


def design_family(
    base: Any,
    *,
    grid: Optional[Mapping[str, Sequence[Any]]] = None,
    random: Optional[Mapping[str, tuple]] = None,
    n: int = 0,
    seed: int = 0,
) -> list:
    """Designs around ``base`` (anything :func:`as_design` takes) with top-level motor keys
    changed: every combination of ``grid``'s value lists, then (if ``random``) ``n`` seeded
    uniform draws of each ``random`` key from its ``(low, high)`` (``poles``: an even integer
    in the range). Both may be given: each grid point gets the random draws. Names are the
    base's with ``-k`` appended, and each design carries the values it was given
    (``Design.varied``), which a sweep's rows have as columns (``lmc.savings`` too). A flux-map
    design keeps its map; tables such as ``[inverter]`` and ``[thermal]`` are kept as they
    are (only top-level keys vary)."""
    import numpy as np

    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    b = as_design(base)
    if b.error is not None:
        raise ValueError(f"base design: {b.error}")
    params = tomllib.loads(b.toml)
    if any(isinstance(v, list) for v in params.values()):
        raise ValueError("design_family needs a motor file with one flux map (no [[flux_maps]])")
    grid = dict(grid or {})
    random = dict(random or {})
    for key in (*grid, *random):
        if key == "name" or key == "flux_map" or isinstance(params.get(key), dict):
            raise ValueError(f"`{key}` cannot be varied")
    if random and n < 1:
        raise ValueError(f"`n` must be >= 1 with `random` (got {n})")
    rng = np.random.default_rng(seed)
    out = []
    for point in itertools.product(*grid.values()):
        for _ in range(n if random else 1):
            p = dict(params)
            p.update(zip(grid, point))
            for key, (lo, hi) in random.items():
                if key == "poles":
                    p[key] = 2 * int(rng.integers(math.ceil(lo / 2), math.floor(hi / 2) + 1))
                else:
                    p[key] = float(rng.uniform(lo, hi))
            p["name"] = f"{b.name}-{len(out)}"
            varied = tuple((k, p[k]) for k in (*grid, *random))
            out.append(Design(p["name"], params_toml(p), b.csv, varied=varied))
    return out


@dataclass(frozen=True)
class Task:
    """One simulation of a sweep: a design on a cycle with a strategy at a DC link."""

    design: Design
    cycle: str
    strategy: str
    vdc: Union[None, float, str]  # None: the motor's own vdc; FUEL_CELL: the stack
    gear_ratio: Optional[float]
    vehicle_name: str
    vehicle_toml: Optional[str]
    version: str

    @property
    def vehicle_hash(self) -> str:
        return hashlib.sha256((self.vehicle_toml or "").encode()).hexdigest()[:16]

    @property
    def key(self) -> str:
        """Hex key of the row: design hash, cycle, strategy, DC link, vdc, gear ratio, vehicle,
        version."""
        ident = [self.design.hash, self.cycle, self.strategy, self.dc_link, self.vdc, self.gear_ratio, self.vehicle_hash, self.version]
        return hashlib.sha256(json.dumps(ident).encode()).hexdigest()[:24]

    @property
    def dc_link(self) -> str:
        """"fuel-cell" (the paper's stack) or "stiff" (at ``vdc``, else the motor's own)."""
        return FUEL_CELL if self.vdc == FUEL_CELL else "stiff"

    def identity(self) -> dict:
        """The row's identifying columns."""
        nan = float("nan")
        return {
            "key": self.key,
            "design": self.design.name,
            "design_hash": self.design.hash,
            "cycle": self.cycle,
            "strategy": self.strategy,
            "vdc": float(self.vdc) if isinstance(self.vdc, (int, float)) else nan,
            "dc_link": self.dc_link,
            "gear_ratio": nan if self.gear_ratio is None else float(self.gear_ratio),
            "vehicle": self.vehicle_name,
            "vehicle_hash": self.vehicle_hash,
            "lmc_version": self.version,
            **self.design.varied_columns(),
        }

    def simulate_kwargs(self) -> dict:
        """The keywords of the `lmc.simulate` call this task makes (besides the motor)."""
        return dict(
            strategy=self.strategy, cycle=self.cycle,
            vdc=self.vdc if isinstance(self.vdc, (int, float)) else None, fuel_cell=self.dc_link == FUEL_CELL,
            gear_ratio=self.gear_ratio, vehicle_toml=self.vehicle_toml, log_every=0,
            thermal=True,
        )


def run_task(task: Task) -> dict:
    """Run one task and return its row. Never raises for a bad design or a failed run: the row
    then has ``status = "error"`` and the message (a Rust panic too); only interpreter exits
    pass through."""
    t0 = time.perf_counter()
    row = task.identity()
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    try:
        motor = task.design.motor()
        result = _lmc.simulate("drive-cycle", motor=motor, **task.simulate_kwargs())
        row.update({k: float(v) for k, v in result.items()})
        row.update(_ratings(motor, result))
        if row["dc_link"] == "stiff":
            row["vdc"] = row["max_vdc_v"]  # the motor's own vdc when none was asked for
        row.update(status="ok", error=None)
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as e:  # noqa: BLE001 - pyo3's PanicException is a BaseException
        row.update(status="error", error=f"{type(e).__name__}: {e}")
    row["task_wall_s"] = time.perf_counter() - t0
    return row


def _schema_of(row: Mapping[str, Any]):
    import pyarrow as pa

    fields = []
    for k in row:
        t = pa.string() if k in TEXT_COLUMNS else pa.int64() if k == "messages" else pa.float64()
        fields.append(pa.field(k, t))
    return pa.schema(fields)


#: Leading columns of every row, in order; `lmc.SIMULATE_KEYS`, :data:`RATING_COLUMNS`,
#: ``task_wall_s`` and ``worker`` follow.
ROW_COLUMNS = (
    "key", "design", "design_hash", "cycle", "strategy", "vdc", "dc_link", "gear_ratio",
    "vehicle", "vehicle_hash", "lmc_version", "status", "error",
)

#: What every row says of heat: the hottest magnet and winding of the run (°C; the run's
#: ``max_magnet_c``/``max_winding_c``), and the design's ratings at its base speed and own
#: ``vdc`` (`Motor.base_speed_rpm`, `Motor.thermal_envelope`: continuous and 30 s, N·m).
RATING_COLUMNS = ("magnet_max_c", "winding_max_c", "base_speed_rpm", "s1_torque_nm", "peak_30s_torque_nm")


def _known() -> set:
    """Every column a row has whatever the design (the rest are the designs' varied values)."""
    return {*ROW_COLUMNS, *_lmc.SIMULATE_KEYS, *RATING_COLUMNS, "task_wall_s", "worker"}


def _ratings(motor: "_lmc.Motor", result: Mapping[str, Any]) -> dict:
    """The :data:`RATING_COLUMNS` of a run of ``motor``."""
    base = motor.base_speed_rpm()
    return {
        "magnet_max_c": float(result["max_magnet_c"]),
        "winding_max_c": float(result["max_winding_c"]),
        "base_speed_rpm": base,
        "s1_torque_nm": float(motor.thermal_envelope(base)),
        "peak_30s_torque_nm": float(motor.thermal_envelope(base, duration_s=30.0)),
    }


def _complete(row: Mapping[str, Any], varied: Sequence[str] = ()) -> dict:
    """The row with every column in order (NaN or None where an error row has none); the
    ``varied`` design columns after the identity."""
    nan = float("nan")
    full = {k: row.get(k) for k in ROW_COLUMNS}
    full.update({k: row.get(k, nan) for k in varied})
    for k in _lmc.SIMULATE_KEYS:
        v = row.get(k)
        if k == "messages":
            full[k] = None if v is None or v != v else int(v)
        else:
            full[k] = nan if v is None else float(v)
    for k in RATING_COLUMNS:
        v = row.get(k)
        full[k] = nan if v is None else float(v)
    full["task_wall_s"] = float(row.get("task_wall_s", nan))
    full["worker"] = row.get("worker")
    return full


class _Store:
    """The Parquet dataset of ``out``: one part per row, ``part-<key>.parquet``."""

    def __init__(self, out: Union[str, os.PathLike]):
        self.dir = Path(out)
        self.dir.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.dir / f"part-{key}.parquet"

    def done(self) -> dict:
        """Key → row of every part with status ok."""
        import pyarrow.parquet as pq

        rows = {}
        for f in sorted(self.dir.glob("part-*.parquet")):
            for r in pq.read_table(f).to_pylist():
                if r.get("status") == "ok":
                    rows[r["key"]] = r
        return rows

    def write(self, row: dict) -> None:
        """Write ``row`` whole or not at all (temporary file, fsync, rename)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        row = _complete(row, [k for k in row if k not in _known()])
        table = pa.Table.from_pylist([row], schema=_schema_of(row))
        final = self.path(row["key"])
        tmp = final.with_name(f".{final.name}.{os.getpid()}.tmp")
        with open(tmp, "wb") as f:
            pq.write_table(table, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, final)


def _progress(total: int, initial: int, enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, initial=initial, unit="run", desc="lmc.sweep")


def _run_local(tasks: Sequence[Task], workers: Optional[int], sink: Callable[[dict], None]) -> None:
    """Threads: `simulate` releases the GIL for the whole run (see ``scripts/sweep_bench.py``)."""
    n = workers or os.cpu_count() or 1
    with ThreadPoolExecutor(max_workers=n) as pool:
        for f in as_completed([pool.submit(run_task, t) for t in tasks]):
            sink(f.result())


def _run_dask(tasks: Sequence[Task], client, retries: int, sink: Callable[[dict], None]) -> None:
    """On a Dask client: tasks on a killed worker are rescheduled by the scheduler; one that
    still fails (KilledWorker after its allowed failures, a lost connection) becomes an error row."""
    from distributed import as_completed as dask_completed

    futures = client.map(run_task, tasks, key=[f"lmc-sweep-{t.key}" for t in tasks], retries=retries, pure=False)
    by_key = {f.key: t for f, t in zip(futures, tasks)}
    for f in dask_completed(futures):
        try:
            row = f.result()
        except Exception as e:  # noqa: BLE001 - the engine's failure, not the design's
            t = by_key[f.key]
            row = {**t.identity(), "status": "error", "error": f"{type(e).__name__}: {e}", "worker": None}
        sink(row)
        f.release()


def _tasks(designs, cycles, strategies, vdc, gear_ratio, vehicle) -> list:
    if isinstance(designs, (str, os.PathLike, Mapping, Design, _lmc.Motor)):
        designs = [designs]
    ds = [as_design(d, k) for k, d in enumerate(designs)]
    cycles = [cycles] if isinstance(cycles, str) else list(cycles)
    strategies = [strategies] if isinstance(strategies, str) else list(strategies)
    for c in cycles:
        if c not in CYCLES:
            raise ValueError(f"`cycles`: unknown cycle {c!r} (known: {', '.join(CYCLES)})")
    for s in strategies:
        if s not in STRATEGIES:
            raise ValueError(f"`strategies`: unknown strategy {s!r} (known: {', '.join(STRATEGIES)})")
    vdcs = list(vdc) if isinstance(vdc, Iterable) and not isinstance(vdc, str) else [vdc]
    gears = list(gear_ratio) if isinstance(gear_ratio, Iterable) else [gear_ratio]
    for name, values in (("vdc", vdcs), ("gear_ratio", gears)):
        for v in values:
            if name == "vdc" and v == FUEL_CELL:
                continue
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                also = f' or "{FUEL_CELL}"' if name == "vdc" else ""
                raise ValueError(f"`{name}` must be None, finite numbers > 0{also} (got {v!r})")
    if vehicle is None:
        vehicle_name, vehicle_toml = "fcev", None
    else:
        p = Path(vehicle)
        vehicle_name, vehicle_toml = p.stem, p.read_text()
    version = _lmc.__version__
    return [
        Task(d, c, s, v, g, vehicle_name, vehicle_toml, version)
        for d, c, s, v, g in itertools.product(ds, cycles, strategies, vdcs, gears)
    ]


def sweep(
    designs,
    cycles: Union[str, Sequence[str]] = ("wltc3b",),
    strategies: Union[str, Sequence[str]] = ("lmc", "mtpa"),
    vdc: Union[None, float, str, Sequence[Union[None, float, str]]] = None,
    client=None,
    out: Union[None, str, os.PathLike] = None,
    retries: int = 2,
    progress: bool = True,
    *,
    gear_ratio: Union[None, float, Sequence[Optional[float]]] = None,
    vehicle: Union[None, str, os.PathLike] = None,
    workers: Optional[int] = None,
):
    """Simulate every design on every cycle with every strategy at every DC-link voltage.

    - ``designs``: motor files (either kind), :class:`lmc.Motor` objects, parameter dicts or
      :class:`Design` objects (one, or a list; see :func:`design_family`).
    - ``cycles``: names of `lmc.simulate`'s cycles; ``strategies``: "lmc", "mtpa", "exact".
    - ``vdc``: ``None`` is a stiff DC link at each design's own ``vdc``, a number (V) a stiff
      link at that voltage (the table is made there), ``"fuel-cell"`` the paper's fuel-cell
      stack (about 240–313 V); a list sweeps them. ``gear_ratio`` (reducer
      ratio; ``None``: the vehicle file's) and ``vehicle`` (a vehicle TOML file; ``None``: the
      built-in FCEV) likewise.
    - ``client``: ``None`` runs here on ``workers`` threads (default: all cores); a
      ``dask.distributed.Client`` runs there, each task retried up to ``retries`` times.
    - ``out``: a folder; each finished row is written to it at once as a Parquet part, and a
      rerun with the same ``out`` skips the rows already there with status "ok" (error rows
      are run again).

    Returns a pandas DataFrame, one row per task in the order designs × cycles × strategies ×
    vdc × gear ratios: the task's columns (``design``, ``design_hash``, ``cycle``,
    ``strategy``, ``vdc`` (the stiff link's voltage; NaN on the fuel-cell stack, whose range
    ``min_vdc_v``..``max_vdc_v`` every row has), ``dc_link``, ``gear_ratio``,
    ``vehicle``), the values :func:`design_family` varied (a column per key), ``status``
    ("ok" or "error"), ``error``, every key of `lmc.simulate`'s
    result (``lmc.SIMULATE_KEYS``: ``dc_j``, ``motor_loss_j``, ``clipped_j`` — the energy not
    delivered —, ``voltage_limited_share``, ``derated_s``, …), the heat columns
    (:data:`RATING_COLUMNS`: ``magnet_max_c``, ``winding_max_c`` — the hottest each reached —
    and the design's ``s1_torque_nm`` / ``peak_30s_torque_nm`` at its ``base_speed_rpm``),
    ``task_wall_s``, ``worker``, ``lmc_version`` and ``key``. A design that fails gives error
    rows; the others finish. A row equals the direct ``lmc.simulate("drive-cycle", motor=…,
    cycle=…, strategy=…, vdc=…, gear_ratio=…, vehicle_toml=…, thermal=True)`` call: the
    motor heated by its ``[thermal]`` network (else the documented default) from its coolant,
    the torque derated near its limits.

    Engines: ``client=None`` runs on threads (``simulate`` releases the GIL for the whole run,
    so 2 threads are as fast as 2 processes). With a ``dask.distributed.Client`` a task on a
    worker that dies is rescheduled by the scheduler; designs travel as plain text (TOML and
    flux-map CSV) and the cycles, vehicle and stack are built into the package, so workers
    need no shared file system — only ``lmc`` installed, of the same version (it is part of
    each row's key).

    Nothing lost: with ``out=DIR`` each finished row is written at once as
    ``DIR/part-<key>.parquet`` (temporary file, fsync, rename); ``pd.read_parquet(DIR)`` reads
    the dataset. The key is the design's content hash, cycle, strategy, vdc, gear ratio,
    vehicle and lmc version.

    CLI: ``python -m lmc sweep motors/paper-fcev.toml --cycles udds,hwfet --strategies
    lmc,mtpa [--vdc 300] --out sweep-out [--scheduler tcp://HOST:8786]``.

    Clusters: by hand, ``dask scheduler --port 8786`` on one machine and ``dask worker
    tcp://HOST:8786 --nworkers 1 --nthreads 1`` on each of the others (each needs
    ``pip install "lmc[sweep]"``), then ``client=Client("tcp://HOST:8786")`` (tested: a worker
    SIGKILLed mid-sweep loses no row); SLURM/PBS/LSF/HTCondor through ``dask_jobqueue``
    (``pip install "lmc[slurm]"``; ``SLURMCluster(cores=1, memory="2GB").scale(64)``, then
    ``client=Client(cluster)``; its job script is checked in the tests, no SLURM here);
    Kubernetes through dask-kubernetes' ``KubeCluster(name="lmc", image=...)`` with an image
    holding ``lmc[sweep]`` (not checked: no cluster here).
    """
    pd = require("pandas", "lmc.sweep")

    if not (isinstance(retries, int) and retries >= 0):
        raise ValueError(f"`retries` must be an int >= 0 (got {retries!r})")
    tasks = _tasks(designs, cycles, strategies, vdc, gear_ratio, vehicle)
    store = _Store(out) if out is not None else None
    rows = store.done() if store is not None else {}
    todo = [t for t in tasks if t.key not in rows]
    bar = _progress(len(tasks), len(tasks) - len(todo), progress)

    def sink(row: dict) -> None:
        if store is not None:
            store.write(row)
        rows[row["key"]] = row
        if bar is not None:
            bar.update(1)

    try:
        if client is None:
            _run_local(todo, workers, sink)
        else:
            _run_dask(todo, client, retries, sink)
    finally:
        if bar is not None:
            bar.close()
    varied = list(dict.fromkeys(k for t in tasks for k in t.design.varied_columns()))
    frame = pd.DataFrame([_complete(rows[t.key], varied) for t in tasks])
    return frame


def savings(frame, baseline: str = "mtpa", strategy: str = "lmc", *, require: Optional[Mapping[str, float]] = None):
    """Per design, cycle and DC link: DC-link energy of ``strategy`` and ``baseline`` (Wh), the
    saving in Wh and in % of the baseline, where it comes from — the motor's loss and the
    inverter's loss of each (Wh; saved = baseline − strategy, so the two savings and the
    change of the shaft work add up to ``saving_wh``) — the energy not delivered (Wh) and the
    shaft work (Wh) of each (a derated run falls behind and does less work); the columns of the values :func:`design_family` varied follow the
    design's name. Rows whose runs are not both ok are left out.

    What the designs sustain follows: ``s1_torque_nm``, ``peak_30s_torque_nm`` (at each
    design's base speed), the hottest magnet and winding of the ``strategy`` run. ``require``
    (e.g. ``{"s1_torque_nm": 150, "peak_30s_torque_nm": 250}``: each a rating column and the
    least it must be) marks ``meets_requirement``; ``rank`` orders, per cycle and DC link,
    the designs that meet it by ``strategy``'s DC energy (1: least; NaN: does not meet it);
    ``pareto`` marks the designs no other design beats on both energy (less) and S1 torque
    (more) in their cycle and DC link. Sorted by cycle, DC link and rank."""
    pd = require_module("pandas", "lmc.sweep")

    ok = frame[frame["status"] == "ok"].copy()
    ok["vdc"] = ok["vdc"].fillna(-1.0)  # NaN does not group; -1 marks the fuel-cell stack
    ok["gear_ratio"] = ok["gear_ratio"].fillna(-1.0)
    idx = ["design", "cycle", "dc_link", "vdc", "gear_ratio"]
    a = ok[ok["strategy"] == strategy].set_index(idx)
    b = ok[ok["strategy"] == baseline].set_index(idx)
    both = a.index.intersection(b.index)
    a, b = a.loc[both], b.loc[both]
    wh = 1.0 / 3600.0
    out = pd.DataFrame(
        {
            f"{strategy}_dc_wh": a["dc_j"] * wh,
            f"{baseline}_dc_wh": b["dc_j"] * wh,
            "saving_wh": (b["dc_j"] - a["dc_j"]) * wh,
            "saving_pct": 100.0 * (b["dc_j"] - a["dc_j"]) / b["dc_j"].abs(),
            f"{strategy}_motor_loss_wh": a["motor_loss_j"] * wh,
            f"{baseline}_motor_loss_wh": b["motor_loss_j"] * wh,
            "motor_loss_saved_wh": (b["motor_loss_j"] - a["motor_loss_j"]) * wh,
            f"{strategy}_inverter_wh": a["inverter_j"] * wh,
            f"{baseline}_inverter_wh": b["inverter_j"] * wh,
            "inverter_loss_saved_wh": (b["inverter_j"] - a["inverter_j"]) * wh,
            f"{strategy}_not_delivered_wh": a["clipped_j"] * wh,
            f"{baseline}_not_delivered_wh": b["clipped_j"] * wh,
            f"{strategy}_shaft_wh": a["shaft_j"] * wh,
            f"{baseline}_shaft_wh": b["shaft_j"] * wh,
        }
    ).reset_index()
    for c in ("s1_torque_nm", "peak_30s_torque_nm", "magnet_max_c", "winding_max_c", "derated_s"):
        out[c if c.endswith("torque_nm") else f"{strategy}_{c}"] = a[c].to_numpy() if c in a else float("nan")
    out = _ranked(out, f"{strategy}_dc_wh", _requirement(require, frame))
    out["vdc"] = out["vdc"].where(out["vdc"] > 0)
    out["gear_ratio"] = out["gear_ratio"].where(out["gear_ratio"] > 0)
    varied = [c for c in frame.columns if c not in _known()]
    if varied:
        by_design = frame.drop_duplicates("design").set_index("design")[varied]
        out = out.join(by_design, on="design")
        out = out[["design", *varied, *(c for c in out.columns if c not in ("design", *varied))]]
    return out


def _requirement(require: Optional[Mapping[str, float]], frame) -> dict:
    """``require`` checked: each key a numeric column of the sweep, each value a finite number."""
    req = dict(require or {})
    for k, v in req.items():
        if k not in frame.columns or k in ROW_COLUMNS:
            raise ValueError(f"`require`: {k!r} is not a column of the sweep (e.g. {', '.join(RATING_COLUMNS[3:])})")
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"`require`: {k!r} must be a finite number (got {v!r})")
    return req


def _ranked(out, energy: str, req: Mapping[str, float]):
    """``meets_requirement``, ``rank`` and ``pareto`` per cycle and DC link (see `savings`)."""
    meets = np.ones(len(out), dtype=bool)
    for k, v in req.items():
        meets &= (out[k] >= v).to_numpy() if k in out else True
    out["meets_requirement"] = meets
    group = ["cycle", "dc_link", "vdc", "gear_ratio"]
    ranks = out[meets].groupby(group)[energy].rank(method="min")
    out["rank"] = ranks.reindex(out.index)
    out["pareto"] = False
    for _, g in out.groupby(group):
        e, t = g[energy].to_numpy(), g["s1_torque_nm"].to_numpy()
        for i, idx in enumerate(g.index):
            beaten = (e <= e[i]) & (t >= t[i]) & ((e < e[i]) | (t > t[i]))
            out.loc[idx, "pareto"] = not beaten.any()
    return out.sort_values([*group, "rank"], na_position="last").reset_index(drop=True)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m lmc sweep DESIGN... [--cycles ...] [--strategies ...] [--vdc ...] --out DIR
    [--scheduler ADDRESS]``: run a sweep and print the savings table."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m lmc sweep", description=main.__doc__)
    ap.add_argument("designs", nargs="+", help="motor TOML files (either kind)")
    ap.add_argument("--cycles", default="wltc3b", help=f"comma-separated, of {','.join(CYCLES)}")
    ap.add_argument("--strategies", default="lmc,mtpa", help="comma-separated, of lmc,mtpa,exact")
    ap.add_argument("--vdc", default="", help='comma-separated stiff DC-link voltages (V) or "fuel-cell" (the stack); none: each design\'s own vdc')
    ap.add_argument("--gear-ratio", type=float, default=None)
    ap.add_argument("--vehicle", default=None, help="vehicle TOML file (default: the built-in FCEV)")
    ap.add_argument("--out", default=None, help="Parquet dataset folder (resumable)")
    ap.add_argument("--scheduler", default=None, help="address of a Dask scheduler (default: local threads)")
    ap.add_argument("--workers", type=int, default=None, help="local threads (default: all cores)")
    ap.add_argument("--retries", type=int, default=2)
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    try:
        vdc = [v.strip() if v.strip() == FUEL_CELL else float(v) for v in a.vdc.split(",") if v.strip()] or None
    except ValueError:
        ap.error(f"--vdc: not a list of numbers: {a.vdc!r}")
    client = None
    if a.scheduler:
        from distributed import Client

        client = Client(a.scheduler)
    try:
        frame = sweep(
            a.designs, cycles=a.cycles.split(","), strategies=a.strategies.split(","), vdc=vdc,
            client=client, out=a.out, retries=a.retries, progress=not a.no_progress,
            gear_ratio=a.gear_ratio, vehicle=a.vehicle, workers=a.workers,
        )
    except (ValueError, OSError) as e:
        print(f"lmc sweep: error: {e}", file=sys.stderr)
        return 1
    finally:
        if client is not None:
            client.close()
    errors = frame[frame["status"] != "ok"]
    for _, r in errors.iterrows():
        print(f"error: {r['design']} / {r['cycle']} / {r['strategy']}: {r['error']}", file=sys.stderr)
    s = savings(frame)
    pd = require("pandas", "lmc.sweep")

    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(s.to_string(index=False, float_format=lambda x: f"{x:.3f}") if len(s) else frame.to_string())
    return 1 if len(errors) else 0
