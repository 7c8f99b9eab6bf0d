"""Model.simulate: arrays over the record the run wrote, equal to `vdyn simulate`."""

import numpy as np
import pandas as pd
import pytest

import vdyn


@pytest.fixture(scope="module")
def run():
    return vdyn.model("quarter_car").simulate(road="C", speed_kmh=60, length_m=500, seed=1)


def test_the_record_has_every_output_for_500_m(run):
    q = vdyn.model("quarter_car")
    # 500 m at 60 km/h is 30 s of record, at 1 ms.
    assert run.data.shape == (30000, 1 + len(q.outputs))
    assert run.names == q.outputs
    assert run.t[0] == pytest.approx(30.001) and run.t[-1] == pytest.approx(60.0)
    assert np.all(np.isfinite(run.data))
    # Deviations from static: the tire force swings about its static value.
    f = run["tire.force"] if "tire.force" in run.names else run.outputs[:, 0]
    assert abs(f.mean()) < f.std()


def test_the_arrays_are_the_record_not_a_copy(run):
    # numpy does not own the memory: it is the Rust buffer the recorder wrote into.
    assert not run.data.flags.owndata
    assert type(run.data.base).__name__ == "PySliceContainer"  # rust-numpy's owner of a Vec
    assert run.data.flags.f_contiguous
    # Columns and the DataFrame are views of that same memory.
    assert np.shares_memory(run.t, run.data)
    assert np.shares_memory(run[run.names[0]], run.data)
    frame = run.to_frame()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == ["t", *run.names]
    assert np.shares_memory(frame.to_numpy(), run.data)


def test_simulate_equals_the_cli(run, vdyn_cli, tmp_path):
    out = tmp_path / "run.csv"
    vdyn_cli("simulate", "--model", "quarter_car", "--road", "C", "--speed", 60,
             "--length", 500, "--seed", 1, "--out", out)
    cli = pd.read_csv(out)
    assert list(cli.columns) == ["t", *[f"{n}_dev" for n in run.names]]
    # The CLI writes t with 6 decimals and every output in full (shortest round trip).
    assert np.abs(cli["t"].to_numpy() - run.t).max() < 1e-6
    assert np.array_equal(cli.to_numpy()[:, 1:], run.outputs)


def test_overrides_and_bad_settings(run):
    q = vdyn.model("quarter_car")
    soft = q.with_params(ct=10000.0).simulate(road="C", speed_kmh=60, length_m=500)
    assert soft.data.shape == run.data.shape
    assert not np.array_equal(soft.outputs, run.outputs)
    with pytest.raises(vdyn.VdynError, match="unknown road class `Q`"):
        q.simulate(road="Q", speed_kmh=60, length_m=500)
    with pytest.raises(vdyn.VdynError, match="speed_kmh must be positive"):
        q.simulate(road="C", speed_kmh=0, length_m=500)
