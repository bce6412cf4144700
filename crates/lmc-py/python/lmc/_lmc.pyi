"""Type stubs of the native module ``lmc._lmc``. SI units: A (peak), V, N·m, rpm, W."""
from os import PathLike
from typing import Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str
PARAMETERS: list[tuple[str, str, str]]  # (name, unit, meaning) of every Motor parameter
REGIONS: list[str]  # names of the active-constraint codes
FLAG_TORQUE_INVALID: int
FLAG_SPEED_INVALID: int
FLAG_VDC_INVALID: int
FLAG_SPEED_BEYOND_TABLE: int
FLAG_VOLTAGE_LIMITED: int
FLAG_CURRENT_LIMITED: int
FLAG_DERATED: int
FLAG_UNREACHABLE: int
FLAG_FALLBACK: int

def flag_names(flags: int) -> list[str]:
    """Names of the flag bits set in ``flags``."""

SIMULATE_KEYS: list[str]  # every key of simulate()'s result, in order

def simulate(scenario_name: str, *, strategy: str = "lmc", motor: Optional["Motor"] = None, speed_rpm: float = 2000.0, cycle: str = "wltc3b", vdc: Optional[float] = None, vehicle_toml: Optional[str] = None, gear_ratio: Optional[float] = None, data_dir: Optional[Union[str, PathLike[str]]] = None, out: Optional[Union[str, PathLike[str]]] = None, log_every: Optional[int] = None) -> dict:
    """Run an lmc-sim scenario; energies in J. ``vdc`` (V): a stiff DC link at that voltage
    (default: the fuel-cell stack on drive cycles, the motor's vdc elsewhere). Cycle, vehicle
    and stack data are built in unless ``data_dir`` is given. With ``out``, log to MCAP."""

class OperatingPoint:
    """Loss-minimizing operating point."""
    id: float  # d current (A)
    iq: float  # q current (A)
    torque_nm: float  # torque achieved (N·m)
    requested_torque_nm: float
    loss_w: float
    copper_w: float
    iron_w: float
    stray_w: float
    voltage_v: float  # peak phase voltage (V)
    current_a: float  # peak current (A)
    feasible: bool  # False: derated to the envelope
    region: str  # "interior", "voltage", "current", "voltage+current"

class LossBreakdown:
    copper: float
    iron: float
    stray: float
    total: float

class Lookup:
    id: float
    iq: float
    torque_nm: float
    flags: int

class Motor:
    def __init__(self, *, ld: float, lq: float, rs: float, psi_m: float, poles: int, i_max: float, vdc: float, c_fe: float, c_str: float, gamma: float, rpm_max: float, voltage_model: str = "no-ohmic-drop", name: str = "custom") -> None: ...
    @staticmethod
    def paper() -> Motor: ...
    @staticmethod
    def strong_iron() -> Motor: ...
    @staticmethod
    def from_texts(toml: str, csv: Optional[str] = None) -> Motor:
        """A motor from its TOML text and (flux-map kind) its map's CSV text."""
    def to_texts(self) -> tuple[str, Optional[str]]:
        """``(toml, csv)``: the motor as plain text (csv None for constant parameters)."""
    def __reduce__(self) -> tuple: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...
    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Motor: ...
    @staticmethod
    def from_toml_str(text: str, base_dir: Optional[Union[str, PathLike[str]]] = None) -> Motor: ...
    @staticmethod
    def from_flux_map(fm: "lmc.FluxMap", *, rs: float, poles: int, i_max: float, vdc: float, rpm_max: float, name: str = "fluxmap", c_str: float = 0.0, loss_ref_rpm: Optional[float] = None, hyst_exponent: float = 1.0, eddy_exponent: float = 2.0, magnet_exponent: float = 2.0, c_fe: Optional[float] = None, gamma: Optional[float] = None, voltage_model: Optional[str] = None) -> Motor: ...  # type: ignore[name-defined]
    kind: str  # "constant" or "flux-map"
    def flux(self, id: float, iq: float) -> tuple[float, float]: ...
    def torque(self, id: float, iq: float) -> float: ...
    def mtpa_field_weakening(self, torque_nm: float, speed_rpm: float, vdc: Optional[float] = None) -> tuple[float, float]: ...
    def to_toml(self) -> str: ...
    name: str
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
    voltage_model: str
    def omega(self, speed_rpm: float) -> float: ...
    def optimal_current(self, torque_nm: float, speed_rpm: float, vdc: Optional[float] = None) -> OperatingPoint: ...
    def optimal_currents(self, torque_nm: npt.ArrayLike, speed_rpm: npt.ArrayLike, vdc: Optional[npt.ArrayLike] = None) -> "lmc.OperatingPoints": ...  # type: ignore[name-defined]
    def max_torque(self, speed_rpm: float, vdc: Optional[float] = None) -> float: ...
    def max_torques(self, speed_rpm: npt.ArrayLike, vdc: Optional[npt.ArrayLike] = None) -> np.ndarray: ...
    def max_torque_point(self, speed_rpm: float, vdc: Optional[float] = None) -> tuple[float, float, float, str]: ...
    def mtpa(self, torque_nm: float) -> tuple[float, float]: ...
    def loss(self, id: float, iq: float, speed_rpm: float) -> LossBreakdown: ...
    def losses(self, id: npt.ArrayLike, iq: npt.ArrayLike, speed_rpm: npt.ArrayLike) -> np.ndarray: ...
    def quartic_coefficients(self, torque_nm: float, speed_rpm: float) -> tuple[float, float, float, float, float]: ...
    def loss_slope(self, torque_nm: float, speed_rpm: float, id: npt.ArrayLike) -> np.ndarray: ...

class Table:
    @staticmethod
    def generate(motor: Motor, *, n_speed: int = 64, n_torque: int = 32) -> Table: ...
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Table: ...
    def save(self, path: Union[str, PathLike[str]]) -> None: ...
    def lookup(self, torque_nm: float, speed_rpm: float, vdc: float) -> Lookup: ...
    def lookup_many(self, torque_nm: npt.ArrayLike, speed_rpm: npt.ArrayLike, vdc: npt.ArrayLike) -> "lmc.Lookups": ...  # type: ignore[name-defined]
    tmax_nm: np.ndarray
    id_a: np.ndarray
    speed_rpm: np.ndarray
    n_speed: int
    n_torque: int
    vdc: float
    rpm_max: float
    nbytes: int
    kind: str  # "constant" or "flux-map"
