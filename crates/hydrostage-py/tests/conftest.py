"""Shared fixtures: the repository, the release CLI, helpers to run it."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "examples"


def cli_path() -> Path:
    """The release `hydrostage` binary: $HYDROSTAGE_BIN, else target/release/hydrostage
    (scripts/test-python builds it first)."""
    return Path(os.environ.get("HYDROSTAGE_BIN", REPO / "target" / "release" / "hydrostage"))


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release -p hydrostage-cli` first")

    def run(*args: str, ok: bool = True) -> subprocess.CompletedProcess:
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, timeout=300)
        if ok and p.returncode != 0:
            raise AssertionError(f"hydrostage {' '.join(map(str, args))} failed:\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args: str) -> dict:
        return json.loads(cli("simulate", *args, "--format", "json").stdout)

    return run


@pytest.fixture(scope="session")
def cli_error(cli):
    """What the CLI prints for a failing command, without its `error: ` prefix."""

    def run(*args: str) -> str:
        p = cli(*args, ok=False)
        assert p.returncode != 0, f"hydrostage {args} should fail"
        text = p.stderr.strip()
        assert text.startswith("error: "), text
        return text[len("error: "):]

    return run
