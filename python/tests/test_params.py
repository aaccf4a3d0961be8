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


def test_study_equals_the_cli(cli, coach_path, track_path):
    coach = railride.Vehicle(coach_path)
    track = railride.Track(track_path)
    mine = railride.study(coach, track, speeds="200", samples={"carbody.mass_kg": "uniform(33000,35000)"},
                          n=6, jobs=1)
    doc = cli.json("study", coach_path, track_path, "--speeds", "200", "--sample",
                   "carbody.mass_kg~uniform(33000,35000)", "--samples", "6", "--quiet")
    assert mine.results_sha256 == doc["results_sha256"]
    assert list(mine.answers()) == doc["answers"]
    runs = mine.to_pandas("runs")
    assert set(runs["variant"]) == {"base", "bars-12hz"}
    assert "carbody.mass_kg" in runs.columns and len(runs) == len(doc["runs"]) * 3
    sens = mine.to_pandas("sensitivity")
    assert set(sens["path"]) == {"carbody.mass_kg"}
    answers = mine.to_pandas("answers")
    centre = answers.query("variant == 'bars-12hz' and position == 'centre' and index == 'n_mvz'")
    assert centre["probability_better"].iloc[0] == 1.0


def test_study_params_of_the_vehicle_apply_to_every_set(coach_path, track_path):
    track = railride.Track(track_path)
    heavy = railride.Vehicle(coach_path, params={"bogies.secondary_damping_n_s_m": 30000.0})
    r = railride.study(heavy, track, speeds=[200.0], variants="base",
                       params={"carbody.mass_kg": "34000,35000"})
    assert r.plan["settings"] == ["bogies.secondary_damping_n_s_m=30000"]
    assert r.sets.shape == (2, 1)
    with pytest.raises(ValueError, match="closest"):
        railride.study(heavy, track, samples={"carbody.mas_kg": "normal(1,1)"}, n=4)
    with pytest.raises(TypeError, match="samples"):
        railride.study(heavy, track, samples=["carbody.mass_kg"])


def test_identify_equals_the_cli(cli, tmp_path):
    from conftest import ROOT
    vehicle = str(ROOT / "vehicles" / "demonstrator.toml")
    targets = str(ROOT / "examples" / "demonstrator-test.toml")
    out = tmp_path / "updated.toml"
    mine = railride.identify(vehicle, targets, output=out)
    doc = cli.json("identify", vehicle, targets)
    assert dict(mine.report)["parameters"] == doc["parameters"]
    assert [p["value"] for p in mine.parameters] == [p["value"] for p in doc["parameters"]]
    assert mine.correlation.shape == (2, 2) and mine.warnings == ()
    updated = railride.Vehicle(out, variant="bars")
    assert abs(updated.first_bending_hz - 13.44) < 0.01
    frame = mine.to_pandas("targets")
    assert len(frame) == 2
    with pytest.raises(ValueError, match="closest"):
        railride.identify(vehicle, targets, free=["carbody.bending_stifness_n_m2"])
    with pytest.raises(ValueError):
        railride.identify(vehicle, targets, output=vehicle)
