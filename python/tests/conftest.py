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


USER_SPEC = """
# The air vehicle with twice the reservoir volume: softer air springs.
[model]
name = "air_big_reservoir"
doc = "tractor_semitrailer_air with a 96 l reservoir per air spring"
gravity = "g"
include = ["parts/tractor.toml", "parts/trailer.toml"]

[[use]]
part = "parts/air_springs.toml"
sets = { axle = "trailer_axle" }

[params]
air_level = { value = 0.0, unit = "m", source = "derived", solve = "trailer.pitch", note = "levelling valve, solved for a level frame" }
m_attached = { value = 0.0, unit = "kg", source = "derived", note = "no suspension body" }
Vr0 = { value = 0.096, unit = "m^3", source = "assumed", note = "twice the paper's reservoir" }
"""


@pytest.fixture
def user_spec(tmp_path):
    """A user's spec in a temporary directory, using the shipped parts."""
    path = tmp_path / "air_big_reservoir.toml"
    path.write_text(USER_SPEC)
    return path
