"""Parameter settings from Python (``Vehicle(..., params=...)``): the same model as the CLI's
``--set`` and as editing the file; the paths listed as ``railride model --params`` lists them;
bad settings raise naming the argument or the path."""

import pytest

import railride


def test_params_equal_the_cli_set_and_the_file_edit(cli, coach_path, tmp_path):
    text = open(coach_path).read()
    edited = tmp_path / "coach.toml"
    edited.write_text(text.replace("mass_kg = 34000.0", "mass_kg = 36000.0", 1))
    mine = railride.Vehicle(coach_path, params={"carbody.mass_kg": 36000.0})
    doc = cli.json("modes", coach_path, "--set", "carbody.mass_kg=36000")
    assert mine.modes().frequency_hz.tolist() == [m["frequency_hz"] for m in doc["modes"]]
    file = railride.Vehicle(edited)
    assert mine.modes().frequency_hz.tolist() == file.modes().frequency_hz.tolist()
    assert mine.with_variant("rigid").first_bending_hz is None
    base = railride.Vehicle(coach_path)
    assert mine.modes().frequency_hz.tolist() != base.modes().frequency_hz.tolist()


def test_parameters_list_what_the_cli_lists(cli, coach_path):
    doc = cli.json("model", coach_path, "--variant", "bars-12hz", "--params")
    mine = railride.Vehicle(coach_path, variant="bars-12hz").parameters()
    assert [(p.path, p.value, p.unit) for p in mine] == [
        (p["path"], p["value"], p["unit"]) for p in doc["parameters"]
    ]
    assert any(p.path == "element.secondary-front.stiffness_n_m" and p.unit == "N/m" for p in mine)


def test_bad_params_raise(coach_path):
    with pytest.raises(TypeError, match="params"):
        railride.Vehicle(coach_path, params=[("carbody.mass_kg", 1.0)])
    with pytest.raises(TypeError, match="params"):
        railride.Vehicle(coach_path, params={"carbody.mass_kg": "36000"})
    with pytest.raises(ValueError, match="closest: carbody.mass_kg"):
        railride.Vehicle(coach_path, params={"carbody.mas_kg": 1.0})
    with pytest.raises(ValueError, match="must be finite"):
        railride.Vehicle(coach_path, params={"carbody.mass_kg": float("nan")})
