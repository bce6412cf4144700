"""Type stubs of the native module ``lmc._lmc``. SI units: A (peak), V, N·m, rpm, W.

Checked against the module by ``python -m mypy.stubtest lmc._lmc`` in the test command."""
from os import PathLike
from typing import Any, Iterator, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "Motor", "OperatingPoint", "OperatingPoints", "LossBreakdown", "Table", "Lookup", "Lookups", "TemperatureEstimator",
    "flag_names", "simulate", "read_log", "SIMULATE_KEYS", "FLAG_TORQUE_INVALID", "FLAG_SPEED_INVALID",
    "FLAG_VDC_INVALID", "FLAG_SPEED_BEYOND_TABLE", "FLAG_VOLTAGE_LIMITED", "FLAG_CURRENT_LIMITED",
    "FLAG_DERATED", "FLAG_UNREACHABLE", "FLAG_FALLBACK", "FLAG_TEMPERATURE_CLAMPED", "PARAMETERS", "FLUX_MAP_PARAMETERS",
    "INVERTER_PARAMETERS", "REGIONS", "__version__",
]
PARAMETERS: list[tuple[str, str, str]]  # (name, unit, meaning) of every constant-parameter Motor parameter
FLUX_MAP_PARAMETERS: list[tuple[str, str, str, Optional[float]]]  # (name, unit, meaning, default) of Motor.from_flux_map
INVERTER_PARAMETERS: list[tuple[str, str, str]]  # (name, unit, meaning) of the keys of Motor(inverter={...}) besides "model"
REGIONS: list[str]  # names of the active-constraint codes
SIMULATE_KEYS: list[str]  # every key of simulate()'s result, in order
FLAG_TORQUE_INVALID: int
FLAG_SPEED_INVALID: int
FLAG_VDC_INVALID: int
FLAG_SPEED_BEYOND_TABLE: int
FLAG_VOLTAGE_LIMITED: int
FLAG_CURRENT_LIMITED: int
FLAG_DERATED: int
FLAG_UNREACHABLE: int
FLAG_FALLBACK: int
FLAG_TEMPERATURE_CLAMPED: int

def flag_names(flags: int) -> list[str]:
    """Names of the flag bits set in ``flags``."""

def read_log(path: Union[str, PathLike[str]], progress: Optional[Any] = None) -> dict[str, dict[str, npt.NDArray[np.float64]]]:
    """Read an lmc-sim MCAP log into ``{topic: {"t_s": array, field: array}}``;
    ``progress(done, total)`` every 65 536 messages and at the end."""

def simulate(scenario_name: str, *, strategy: str = "lmc", motor: Union[Motor, str, PathLike[str], None] = None, speed_rpm: float = 2000.0, cycle: str = "wltc3b", vdc: Optional[float] = None, fuel_cell: bool = False, vehicle_toml: Optional[str] = None, gear_ratio: Optional[float] = None, data_dir: Optional[Union[str, PathLike[str]]] = None, out: Optional[Union[str, PathLike[str]]] = None, log_every: Optional[int] = None, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None, thermal: Union[bool, dict[str, float], None] = None, initial_temp_c: Optional[float] = None, temp_bias_c: float = 0.0, magnet_temps_c: Optional[Sequence[float]] = None, repeat: int = 1, estimator: str = "truth", controller_thermal: Optional[dict[str, float]] = None, dead_time_s: Optional[float] = None, winding_temps_c: Optional[Sequence[float]] = None, derate: bool = True, derate_band_k: float = 10.0) -> dict[str, Any]:
    """Run an lmc-sim scenario ("torque-steps", "envelope", "vdc-sag", "drive-cycle",
    "headroom", "temperature", "estimator": one drive-cycle run; the CLI runs its matrix) with a strategy ("lmc", "lmc-motor", "lmc-drive", "mtpa",
    "exact") on ``motor`` (an ``lmc.Motor`` or a motor file's path); energies in J. The DC link is stiff at the motor's vdc, or at
    ``vdc`` (V); ``fuel_cell=True`` runs drive cycles on the paper's fuel-cell stack. Cycle,
    vehicle and stack data are built in unless ``data_dir`` is given. With ``out``, log to
    MCAP (``log_every``: every n-th 125 µs tick; default 1, drive cycles 160 = 50 Hz, about
    245 bytes per logged instant).
    Temperatures (°C): the plant fixed at ``magnet_temp_c``/``winding_temp_c``, or heated by
    the thermal network (``thermal=True`` or a dict of its keys); the controller's table set
    over ``magnet_temps_c`` blended at its estimate (plant + ``temp_bias_c``); ``repeat``
    drives the cycle that many times. With the thermal plant the torque command is derated
    (``derate``) linearly over the last ``derate_band_k`` K below the motor's ``[thermal]``
    ``winding_max_c``/``magnet_max_c`` (``derated_s``: the time it was)."""

@final
class OperatingPoint:
    """Loss-minimizing operating point."""
    @property
    def id_a(self) -> float: ...  # d current (A)
    @property
    def iq_a(self) -> float: ...  # q current (A)
    @property
    def torque_nm(self) -> float: ...  # torque achieved (N·m)
    @property
    def requested_torque_nm(self) -> float: ...
    @property
    def loss_w(self) -> float: ...
    @property
    def copper_w(self) -> float: ...
    @property
    def iron_w(self) -> float: ...
    @property
    def stray_w(self) -> float: ...
    @property
    def inverter_w(self) -> float: ...  # the inverter's loss (W)
    @property
    def voltage_v(self) -> float: ...  # peak phase voltage (V)
    @property
    def current_a(self) -> float: ...  # peak current (A)
    @property
    def feasible(self) -> bool: ...  # False: derated to the envelope
    @property
    def region(self) -> str: ...  # "interior", "voltage", "current", "voltage+current"
    def __iter__(self) -> Iterator[float]:
        """Unpacks as ``(id_a, iq_a)`` (deprecated; DeprecationWarning)."""

@final
class OperatingPoints:
    """Vectorised result of ``Motor.optimal_currents`` (arrays of the broadcast shape)."""
    @property
    def id_a(self) -> np.ndarray: ...
    @property
    def iq_a(self) -> np.ndarray: ...
    @property
    def torque_nm(self) -> np.ndarray: ...
    @property
    def loss_w(self) -> np.ndarray: ...
    @property
    def copper_w(self) -> np.ndarray: ...
    @property
    def iron_w(self) -> np.ndarray: ...
    @property
    def stray_w(self) -> np.ndarray: ...
    @property
    def inverter_w(self) -> np.ndarray: ...
    @property
    def voltage_v(self) -> np.ndarray: ...
    @property
    def current_a(self) -> np.ndarray: ...
    @property
    def feasible(self) -> np.ndarray: ...
    @property
    def region_code(self) -> np.ndarray: ...  # index into lmc.REGIONS

@final
class LossBreakdown:
    @property
    def copper_w(self) -> float: ...
    @property
    def iron_w(self) -> float: ...
    @property
    def stray_w(self) -> float: ...
    @property
    def total_w(self) -> float: ...  # the motor's loss
    @property
    def inverter_w(self) -> float: ...
    @property
    def drive_w(self) -> float: ...  # motor + inverter

@final
class Lookup:
    @property
    def id_a(self) -> float: ...
    @property
    def iq_a(self) -> float: ...
    @property
    def torque_nm(self) -> float: ...
    @property
    def flags(self) -> int: ...

@final
class Lookups:
    """Vectorised result of ``Table.lookup_many`` (float32 arrays, flags uint16)."""
    @property
    def id_a(self) -> np.ndarray: ...
    @property
    def iq_a(self) -> np.ndarray: ...
    @property
    def torque_nm(self) -> np.ndarray: ...
    @property
    def flags(self) -> np.ndarray: ...

@final
class Motor:
    def __new__(cls, **kwargs: Any) -> Motor:
        """Keywords: every name of ``PARAMETERS`` (required unless it has a default), ``voltage_model``, ``name``,
        ``inverter`` (a dict), ``thermal`` (a dict of ``[thermal]`` keys over the default network)."""
    @staticmethod
    def paper() -> Motor: ...
    @staticmethod
    def strong_iron() -> Motor: ...
    @staticmethod
    def from_texts(toml: str, csv: Union[str, dict[str, str], None] = None) -> Motor:
        """A motor from its TOML text and (flux-map kind) its map's CSV text, or ``{file: text}`` of maps at several magnet temperatures."""
    def to_texts(self) -> tuple[str, Union[str, dict[str, str], None]]:
        """``(toml, csv)``: the motor as plain text (csv None for constant parameters, a dict for maps at several temperatures)."""
    def __reduce__(self) -> tuple[Any, tuple[str, Union[str, dict[str, str], None]]]: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Motor: ...
    @staticmethod
    def from_toml_str(text: str, base_dir: Optional[Union[str, PathLike[str]]] = None) -> Motor: ...
    @staticmethod
    def from_flux_map(fm: Any, *, name: str = "fluxmap", voltage_model: Optional[str] = None, inverter: Optional[dict[str, Any]] = None, **kwargs: Any) -> Motor:
        """Keywords: the names of ``FLUX_MAP_PARAMETERS``; ``inverter``: a dict of ``INVERTER_PARAMETERS`` names and ``model``."""
    @property
    def kind(self) -> str: ...  # "constant" or "flux-map"
    @property
    def name(self) -> str: ...
    @property
    def voltage_model(self) -> str: ...
    @property
    def inverter(self) -> dict[str, Any]: ...  # INVERTER_PARAMETERS names (SI) and "model"
    @property
    def objective(self) -> str: ...  # "drive" (default) or "motor": what the solvers minimize by default
    def with_objective(self, objective: str) -> Motor: ...
    @property
    def thermal(self) -> Optional[dict[str, float]]: ...  # the [thermal] table, None without one
    def with_thermal(self, thermal: Optional[dict[str, float]]) -> Motor: ...
    def base_speed_rpm(self, vdc: Optional[float] = None) -> float: ...
    def thermal_envelope(self, speed_rpm: npt.ArrayLike, *, duration_s: Optional[float] = None, coolant_c: Optional[float] = None, winding_max_c: Optional[float] = None, magnet_max_c: Optional[float] = None, thermal: Optional[dict[str, float]] = None, vdc: Optional[float] = None) -> Any: ...  # float for a number, else an array shaped like speed_rpm
    # The parameters of PARAMETERS (constant kind) or FLUX_MAP_PARAMETERS (flux-map kind),
    # read through __getattr__; those the motor's kind lacks raise AttributeError.
    ld: float
    lq: float
    rs: float
    psi_m: float
    poles: int
    i_max: float
    vdc: float
    c_fe: float
    c_str: float
    gamma: float
    rpm_max: float
    modulation_limit: float
    voltage_reserve: float
    temp_ref_c: float
    psi_m_temp_coeff: float
    rs_temp_coeff: float
    loss_ref_rpm: float
    hyst_exponent: float
    eddy_exponent: float
    magnet_exponent: float
    def flux(self, id_a: float, iq_a: float) -> tuple[float, float]: ...
    def torque(self, id_a: float, iq_a: float, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> float: ...
    def mtpa_field_weakening(self, torque_nm: float, speed_rpm: float, vdc: Optional[float] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> OperatingPoint: ...
    def to_toml(self) -> str: ...
    def omega(self, speed_rpm: float) -> float: ...
    def optimal_current(self, torque_nm: float, speed_rpm: float, vdc: Optional[float] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None, objective: Optional[str] = None) -> OperatingPoint: ...
    def optimal_currents(self, torque_nm: npt.ArrayLike, speed_rpm: npt.ArrayLike, vdc: Optional[npt.ArrayLike] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None, objective: Optional[str] = None) -> OperatingPoints: ...
    def max_torque(self, speed_rpm: float, vdc: Optional[float] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> float: ...
    def max_torques(self, speed_rpm: npt.ArrayLike, vdc: Optional[npt.ArrayLike] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> np.ndarray: ...
    def max_torque_point(self, speed_rpm: float, vdc: Optional[float] = None, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> tuple[float, float, float, str]: ...
    def mtpa(self, torque_nm: float, *, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> tuple[float, float]: ...
    def loss(self, id_a: float, iq_a: float, speed_rpm: float, vdc: Optional[float] = None) -> LossBreakdown: ...
    def losses(self, id_a: npt.ArrayLike, iq_a: npt.ArrayLike, speed_rpm: npt.ArrayLike) -> np.ndarray: ...
    def quartic_coefficients(self, torque_nm: float, speed_rpm: float) -> tuple[float, float, float, float, float]: ...
    def loss_slope(self, torque_nm: float, speed_rpm: float, id_a: npt.ArrayLike) -> np.ndarray: ...

@final
class Table:
    @staticmethod
    def generate(motor: Motor, *, n_speed: Optional[int] = None, n_torque: Optional[int] = None, magnet_temps_c: Optional[Sequence[float]] = None, objective: Optional[str] = None, winding_temps_c: Optional[Sequence[float]] = None) -> Table: ...
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Table: ...
    def save(self, path: Union[str, PathLike[str]]) -> None: ...
    def lookup(self, torque_nm: float, speed_rpm: float, vdc: float, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> Lookup: ...
    def lookup_many(self, torque_nm: npt.ArrayLike, speed_rpm: npt.ArrayLike, vdc: npt.ArrayLike, magnet_temp_c: Optional[float] = None, winding_temp_c: Optional[float] = None) -> Lookups: ...
    @property
    def magnet_temps_c(self) -> Optional[list[float]]: ...
    @property
    def winding_temps_c(self) -> Optional[list[float]]: ...
    @property
    def tmax_nm(self) -> np.ndarray: ...
    @property
    def id_a(self) -> np.ndarray: ...
    @property
    def speed_rpm(self) -> np.ndarray: ...
    @property
    def n_speed(self) -> int: ...
    @property
    def n_torque(self) -> int: ...
    @property
    def vdc(self) -> float: ...
    @property
    def rpm_max(self) -> float: ...
    @property
    def nbytes(self) -> int: ...
    @property
    def kind(self) -> str: ...  # "constant" or "flux-map"


@final
class TemperatureEstimator:
    """Magnet and winding temperature without a sensor from a drive's log (°C)."""
    def __new__(cls, motor: Motor, *, mode: str = "fused", thermal: Optional[dict[str, float]] = None, coolant_c: float = 65.0, initial_c: Optional[float] = None) -> TemperatureEstimator: ...
    def run(self, dt_s: float, id_a: npt.ArrayLike, iq_a: npt.ArrayLike, ud_v: npt.ArrayLike, uq_v: npt.ArrayLike, speed_rpm: npt.ArrayLike, coolant_c: Optional[npt.ArrayLike] = None) -> dict[str, npt.NDArray[Any]]:
        """Keys ``magnet_c``, ``winding_c``, ``magnet_sigma_k`` (float64) and ``observed`` (bool), one per sample."""
    @property
    def magnet_c(self) -> float: ...
    @property
    def winding_c(self) -> float: ...
    @property
    def mode(self) -> str: ...
