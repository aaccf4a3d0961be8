"""Fixtures: the repository's data files and the railride CLI the Python numbers are checked
against (RAILRIDE_BIN, else the binary `cargo test` or `cargo build` left in target/)."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _cli() -> str:
    env = os.environ.get("RAILRIDE_BIN")
    if env:
        return env
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("debug", "release"):
        p = target / profile / "railride"
        if p.exists():
            return str(p)
    found = shutil.which("railride")
    if found:
        return found
    raise RuntimeError(
        "the railride CLI is needed to compare against: run `cargo build` first or set RAILRIDE_BIN"
    )


@pytest.fixture(scope="session")
def cli():
    """cli(*args) -> CompletedProcess; cli.json(*args) -> the parsed --json document."""
    exe = _cli()

    class Cli:
        def __call__(self, *args, check=True):
            return subprocess.run(
                [exe, *map(str, args)], cwd=ROOT, capture_output=True, text=True, check=check
            )

        def json(self, *args):
            return json.loads(self(*args, "--json").stdout)

        def error(self, *args):
            r = self(*args, check=False)
            assert r.returncode == 2, r.stderr
            return r.stderr.strip().removeprefix("railride: error: ")

    return Cli()


@pytest.fixture(scope="session")
def coach_path():
    return str(ROOT / "vehicles" / "coach.toml")


@pytest.fixture(scope="session")
def track_path():
    return str(ROOT / "tracks" / "ore-b176-low.toml")
