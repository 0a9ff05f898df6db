"""Shared fixtures for the FMPy cross-check. `cargo xtask test` sets FMU_DIR, COSIM_BIN, REPO_ROOT."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(os.environ.get("REPO_ROOT", pathlib.Path(__file__).resolve().parents[2]))
FMU_DIR = pathlib.Path(os.environ.get("FMU_DIR", ROOT / "target" / "fmu"))
RELEASE = ROOT / "target" / "release"


@pytest.fixture(scope="session")
def fmu_dir():
    return FMU_DIR


def fmu_path(name):
    p = FMU_DIR / f"{name}.fmu"
    if not p.exists():
        pytest.fail(f"{p} does not exist: run `cargo xtask fmu` first")
    return str(p)


def example_bin(name):
    p = RELEASE / "examples" / name
    if not p.exists():
        pytest.fail(f"{p} does not exist: `cargo test --release --workspace` builds the examples")
    return str(p)
