"""Exports: C sources and an FMU that FMPy simulates."""

import fmpy
import pytest

import vdyn


def test_export_c_writes_header_and_source(tmp_path):
    files = vdyn.model("quarter_car").export_c(tmp_path)
    assert sorted(f.name for f in files) == ["quarter_car.c", "quarter_car.h"]
    assert "quarter_car" in (tmp_path / "quarter_car.h").read_text()


def test_an_exported_fmu_runs_in_fmpy(tmp_path):
    path = tmp_path / "quarter_car.fmu"
    platforms = vdyn.model("quarter_car").export_fmu(path)
    assert "linux64" in platforms
    md = fmpy.read_model_description(str(path))
    assert md.modelName == "quarter_car"
    result = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.5,
                               output_interval=0.01)
    assert len(result) > 10


def test_an_export_refuses_overrides(tmp_path):
    q = vdyn.model("quarter_car").with_params(ks=1e5)
    with pytest.raises(vdyn.VdynError, match="overrides"):
        q.export_c(tmp_path)


def test_a_user_spec_exports(tmp_path, user_spec):
    files = vdyn.load(user_spec).export_c(tmp_path)
    assert {f.name for f in files} == {"air_big_reservoir.c", "air_big_reservoir.h"}
