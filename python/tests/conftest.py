"""Shared fixtures: the `vdyn` command to compare with, and a user spec."""

import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def vdyn_cli():
    """A function running the `vdyn` command: $VDYN_BIN (CI: the binary `cargo test`
    built), else `cargo run --release -p vdyn` in this checkout."""
    binary = os.environ.get("VDYN_BIN")
    if binary:
        command = [binary]
    else:
        assert shutil.which("cargo"), "set VDYN_BIN to a vdyn binary, or install cargo"
        command = ["cargo", "run", "--quiet", "--release", "-p", "vdyn", "--"]

    def run(*args):
        done = subprocess.run(
            [*command, *map(str, args)], cwd=REPO, capture_output=True, text=True
        )
        assert done.returncode == 0, f"vdyn {' '.join(map(str, args))}:\n{done.stderr}"
        return done

    return run


@pytest.fixture
def user_spec(tmp_path):
    """A user's spec in a temporary directory, using the shipped parts: the worked
    example's air vehicle with twice the reservoir volume."""
    path = tmp_path / "air_big_reservoir.toml"
    shutil.copyfile(REPO / "examples" / "python" / "air_big_reservoir.toml", path)
    return path
