"""requirements.lock (scripts/lock.sh) pins every runtime dependency of pyproject.toml, and the
image installs from it."""
from __future__ import annotations

import tomllib
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[2]


def _lock() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        name, sep, version = line.partition("==")
        assert sep and version and " " not in line, f"not an exact pin: {line!r}"
        assert canonicalize_name(name) not in pins, f"pinned twice: {name}"
        pins[canonicalize_name(name)] = version
    return pins


def _roots() -> list[Requirement]:
    with open(ROOT / "pyproject.toml", "rb") as fh:
        return [Requirement(r) for r in tomllib.load(fh)["project"]["dependencies"]]


def test_lock_pins_every_pyproject_dependency_within_its_range() -> None:
    pins = _lock()
    for req in _roots():
        name = canonicalize_name(req.name)
        assert name in pins, f"{req} is not in requirements.lock: run scripts/lock.sh"
        assert req.specifier.contains(pins[name], prereleases=True), (
            f"requirements.lock pins {name}=={pins[name]}, outside pyproject's {req}: run scripts/lock.sh")


def test_lock_pins_what_the_extras_of_the_dependencies_pull_in() -> None:
    """uvicorn[standard], celery[redis], psycopg[binary]: the extras' own requirements are pinned
    too (psycopg-binary is what makes psycopg work in the slim image)."""
    pins = _lock()
    for req in _roots():
        for extra in req.extras:
            for sub in map(Requirement, metadata.distribution(req.name).requires or []):
                if sub.marker is not None and sub.marker.evaluate({"extra": extra}) \
                        and not sub.marker.evaluate({"extra": ""}):
                    assert canonicalize_name(sub.name) in pins, f"{req} needs {sub}, not in requirements.lock"


def test_the_image_installs_from_the_lock_without_resolving() -> None:
    dockerfile = (ROOT / "Dockerfile").read_text()
    assert "COPY requirements.lock" in dockerfile
    assert "pip install --no-deps -r requirements.lock" in dockerfile
    assert "pip install --no-deps ." in dockerfile  # the project itself adds nothing unpinned
    base = [line.split()[1] for line in dockerfile.splitlines() if line.startswith("FROM ")]
    assert base and all(":" in b and b.split(":")[1][0].isdigit() and b.split(":")[1].count(".") >= 2 for b in base), base
