"""Optional dependencies: import one, or say which extra of ``lmc`` installs it."""
import importlib
from types import ModuleType

#: The extra of ``lmc`` (pyproject's optional dependencies) that installs each package.
EXTRA_OF = {
    "femagtools": "femag",
    "scipy": "syre",
    "matplotlib": "plot",
    "mcap": "sim",
    "pandas": "sweep",
    "pyarrow": "sweep",
    "distributed": "sweep",
    "tqdm": "sweep",
}


def require(module: str, what: str, extra: "str | None" = None) -> ModuleType:
    """``import module`` (a dotted name) for ``what``; an ImportError naming the extra to
    install where it is missing (``extra``, else the package's own in :data:`EXTRA_OF`)."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        top = module.split(".")[0]
        extra = extra or EXTRA_OF.get(top)
        hint = f"pip install 'lmc[{extra}]'" if extra else f"pip install {top}"
        raise ImportError(f"{what} needs the `{top}` package: {hint}") from e
