"""Models: compiled in, loaded from specs, parameters, statics, modes, spec errors."""

import numpy as np
import pytest

import vdyn


def test_compiled_in_models_are_listed():
    names = [m.name for m in vdyn.models()]
    assert vdyn.LEAF_MODEL in names and vdyn.AIR_MODEL in names and "quarter_car" in names
    q = vdyn.model("quarter_car")
    assert q.source == "compiled in"
    assert q.coordinates == ["sprung.z", "wheel.z"]
    assert q.axles == ["1"]
    with pytest.raises(vdyn.VdynError, match="unknown model `no_such`"):
        vdyn.model("no_such")


def test_a_shipped_spec_loads_as_the_compiled_in_model():
    loaded = vdyn.load(vdyn.specs_dir() / "quarter_car.toml")
    assert loaded.content_hash == vdyn.model("quarter_car").content_hash
    assert loaded.source.endswith("quarter_car.toml")


def test_a_user_spec_loads_with_the_shipped_parts(user_spec):
    m = vdyn.load(user_spec)
    assert m.name == "air_big_reservoir"
    assert m.params["Vr0"].value == 0.096
    air = vdyn.model(vdyn.AIR_MODEL)
    assert m.params["Vr0"].value == 2 * air.params["Vr0"].value
    # Softer springs: the slowest trailer heave mode is lower than the paper's air vehicle.
    assert m.content_hash != air.content_hash


def test_a_spec_error_raises_with_its_location(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        '[model]\nname = "bad"\ngravity = "g"\n\n[params]\n'
        'g = { value = 9.81, unit = "m/s^2", source = "paper", note = "standard" }\n'
        '\n[[body]]\nname = "b"\nmass = "m_missing"\ndofs = ["z"]\n'
    )
    with pytest.raises(vdyn.SpecError) as e:
        vdyn.load(bad)
    err = e.value
    assert err.file.endswith("bad.toml")
    assert (err.line, err.column) == (10, 9)
    assert "m_missing" in err.message
    assert f"{err.file}:10:9" in str(err)
    assert err.diagnostics[0]["line"] == 10
    assert isinstance(err, vdyn.VdynError)


def test_a_missing_spec_file_raises_a_spec_error(tmp_path):
    with pytest.raises(vdyn.SpecError, match="nope.toml") as e:
        vdyn.load(tmp_path / "nope.toml")
    assert e.value.line is None


def test_params_carry_value_unit_source_and_range():
    p = vdyn.model("quarter_car").params
    assert (p["ks"].value, p["ks"].unit, p["ks"].source) == (313700.0, "N/m", "paper")
    assert p["ct"].range == (4000.0, 10000.0)
    assert p["ks"].range is None
    assert not p["ks"].derived


def test_overrides_change_the_model_and_are_checked():
    q = vdyn.model("quarter_car")
    stiff = q.with_params(ks=2 * 313700.0)
    assert stiff.params["ks"].value == 627400.0
    assert stiff.overrides == {"ks": 627400.0}
    assert q.params["ks"].value == 313700.0
    # Static deflection halves with twice the spring rate (sprung mass on the spring).
    x0, x1 = q.equilibrium(), stiff.equilibrium()
    d0, d1 = x0[0] - x0[1], x1[0] - x1[1]
    assert d1 == pytest.approx(d0 / 2, rel=1e-9)
    with pytest.raises(vdyn.VdynError, match="unknown parameter `k_s`"):
        q.with_params(k_s=1.0)
    with pytest.raises(vdyn.VdynError, match="ms"):
        q.with_params(ms=float("nan"))
    with pytest.raises(vdyn.VdynError, match="mu"):
        q.with_params(mu=-1.0)


def test_equilibrium_and_axle_loads():
    q = vdyn.model("quarter_car")
    x = q.equilibrium()
    assert x.shape == (2,) and x.dtype == np.float64
    g, ms, mu = 9.81, 5780.0, 375.0
    assert q.axle_loads() == pytest.approx([(ms + mu) * g], rel=1e-12)


def test_modes_of_the_quarter_car_are_its_closed_form_ones():
    m = vdyn.model("quarter_car").modes()
    assert m["natural_hz"].shape == (2,)
    # Body bounce on the series springs, wheel hop on both.
    ks, kt, ms, mu = 313700.0, 1960000.0, 5780.0, 375.0
    body = np.sqrt(ks * kt / (ks + kt) / ms) / (2 * np.pi)
    hop = np.sqrt((ks + kt) / mu) / (2 * np.pi)
    assert m["natural_hz"] == pytest.approx([body, hop], rel=0.05)
    assert m["participation"].shape == (2, 2)
    assert m["participation"].sum(axis=1) == pytest.approx([1.0, 1.0])
    assert m["kind"] == ["heave", "heave"]
    assert m["dominant"][0].startswith("sprung.z")
    assert np.all((m["damping_ratio"] > 0) & (m["damping_ratio"] < 1))
