"""Shared fixtures: the command-line binary (to compare with) and short cases."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `locodyn` binary: $LOCODYN_BIN, or the workspace's debug build (built if absent)."""
    env = os.environ.get("LOCODYN_BIN")
    if env:
        return Path(env)
    path = REPO / "target" / "debug" / "locodyn"
    if not path.exists():
        subprocess.run(["cargo", "build", "-p", "locodyn-cli"], cwd=REPO, check=True)
    return path


def run_cli(cli: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True)


# A short reference run: 1 s with 0.2 s settling keeps the flat impact, every bearing and the
# spectra, and runs in about a second.
SHORT = {"run.duration_s": 1.0, "run.settle_time_s": 0.2}
SHORT_SET = [f"{k}={v}" for k, v in SHORT.items()]
