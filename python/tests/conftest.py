"""Shared fixtures: the repository root and the ``marmot`` binary the
package is compared with (``MARMOT_BIN``, else ``target/debug/marmot``)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs ``marmot ARGS...`` in the repository root; returns the completed process."""
    binary = pathlib.Path(os.environ.get("MARMOT_BIN", ROOT / "target" / "debug" / "marmot"))
    if not binary.is_file():
        pytest.fail(f"no marmot binary at {binary}: build it (cargo build -p marmot) or set MARMOT_BIN")

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(binary), "--quiet", *args], cwd=ROOT, capture_output=True, text=True, timeout=600
        )

    return run
