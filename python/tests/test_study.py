"""vdyn.study and vdyn.sensitivity: the CLI's directory and tables, to the byte."""

import pathlib
import subprocess
import sys

import pandas as pd
import pytest

import vdyn

CELLS = dict(roads=["C"], speeds=[40, 80], length_m=500)
PAIR = [vdyn.LEAF_MODEL, vdyn.AIR_MODEL]


def cli_args(**cells):
    return ["--roads", ",".join(cells["roads"]), "--speeds", ",".join(map(str, cells["speeds"])),
            "--length", cells["length_m"], "--no-plots", "--no-progress"]


def test_a_two_cell_study_equals_the_clis(tmp_path, vdyn_cli):
    result = vdyn.study(PAIR, out=tmp_path / "py", progress=False, **CELLS)
    vdyn_cli("study", "--models", ",".join(PAIR), "--out", tmp_path / "cli", *cli_args(**CELLS))
    for table in ["dlc.csv", "delta_dlc.csv"]:
        ours = (tmp_path / "py" / table).read_bytes()
        assert ours == (tmp_path / "cli" / table).read_bytes(), table
    assert result.computed == 4 and result.reused == 0 and not result.failures
    assert set(result.dlc["model"]) == set(PAIR)
    assert len(result.delta) == 2 * 3  # two cells, axles 4-6
    # The same configuration: the CLI's directory resumes from Python, nothing recomputed.
    again = vdyn.study(PAIR, out=tmp_path / "cli", progress=False, **CELLS)
    assert again.computed == 0 and again.reused == 4
    pd.testing.assert_frame_equal(again.dlc, result.dlc)


def test_a_study_of_a_user_spec_and_a_progress_callback(tmp_path, user_spec):
    soft = vdyn.load(user_spec)
    events = []
    done = vdyn._native.run_study(
        [soft], ["C"], [60.0], str(tmp_path / "s"), seeds=1, seed=1, length_m=500.0,
        dt=vdyn.DEFAULT_DT_S, transient_s=vdyn.DEFAULT_TRANSIENT_S,
        batches=vdyn.DEFAULT_BATCHES, baseline=None, variant=None, axles=None, set=[],
        sweep=[], threads=None, fresh=False, limit=None, max_hours=1.0, sensitivity=None,
        progress=events.append,
    )
    assert done["computed"] == 1
    assert events[0] == ("start", 1, 0)
    assert events[1][0] == "done" and "air_big_reservoir" in events[1][1] and events[1][2] is None
    dlc = pd.read_csv(tmp_path / "s" / "dlc.csv")
    assert list(dlc["model"].unique()) == ["air_big_reservoir"]


def test_study_settings_are_checked(tmp_path):
    q = vdyn.model("quarter_car")
    with pytest.raises(vdyn.VdynError, match="with_params"):
        vdyn.study([q.with_params(ks=1e5)], out=tmp_path, progress=False, **CELLS)
    with pytest.raises(vdyn.VdynError, match="unknown model `nope`"):
        vdyn.study(["nope"], out=tmp_path, progress=False, **CELLS)
    with pytest.raises(vdyn.VdynError, match="unknown parameter `no_such`"):
        vdyn.study([q], out=tmp_path, set={"no_such": 1.0}, progress=False, **CELLS)


def test_a_sensitivity_equals_the_clis(tmp_path, vdyn_cli):
    cells = dict(roads=["C"], speeds=[60], length_m=500)
    result = vdyn.sensitivity(PAIR, out=tmp_path / "py", params=["c_tyre"], only=True,
                              progress=False, **cells)
    vdyn_cli("sensitivity", "--models", ",".join(PAIR), "--param", "c_tyre", "--only",
             "--out", tmp_path / "cli", *cli_args(**cells))
    for table in ["dlc.csv", "delta_dlc.csv", "sensitivity.csv"]:
        assert (tmp_path / "py" / table).read_bytes() == (tmp_path / "cli" / table).read_bytes(), table
    assert set(result.sensitivity["parameter"]) == {"c_tyre"}


def test_the_worked_example_draws_its_figure(tmp_path):
    script = pathlib.Path(__file__).resolve().parents[2] / "examples/python/compare_suspensions.py"
    done = subprocess.run([sys.executable, script, tmp_path], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "15 scenarios computed" in done.stdout
    assert (tmp_path / "compare_suspensions.png").stat().st_size > 10_000
    assert (tmp_path / "compare_suspensions_study" / "dlc.csv").exists()


def test_a_study_draws_tqdm_progress(tmp_path, capfd):
    import tqdm  # noqa: F401  (installed by .ci/run: the bar is drawn only with it)

    vdyn.study(["quarter_car"], roads=["C"], speeds=[60], length_m=100, out=tmp_path)
    err = capfd.readouterr().err
    assert "vdyn study" in err and "1/1" in err
