"""seakeep: seakeeping analysis service (strip theory + nonlinear time domain)."""
from __future__ import annotations


def __getattr__(name: str) -> str:
    """``__version__`` on first use: ``importlib.metadata`` costs ~30-60 ms of every CLI start."""
    if name != "__version__":
        raise AttributeError(f"module 'seakeep' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("seakeep")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        value = "0.0.0"
    globals()["__version__"] = value
    return value
