"""Bad input, per public function: a wrong type raises TypeError naming the argument, a wrong
shape or value raises ValueError naming the argument (the Python name: `speed_kmh`, `fs`,
`speeds`, `length_m`, never a CLI flag such as `--speed`), and where the CLI refuses the same
value its message is the library's with the field renamed (file, value and rule unchanged)."""

import re

import numpy as np
import pytest

import railride


@pytest.fixture(scope="module")
def coach(coach_path):
    return railride.Vehicle(coach_path)


@pytest.fixture(scope="module")
def track(track_path):
    return railride.Track(track_path)


def no_flag(message):
    """The message names no command-line flag."""
    assert not re.search(r"`--[a-z]", message), message
    return message


def raises(exc, arg, call):
    with pytest.raises(exc) as e:
        call()
    msg = no_flag(str(e.value))
    assert arg in msg, (arg, msg)
    return msg


Z = np.zeros(3000)


def type_cases(coach, track, coach_path):
    return [
        ("speed_kmh", lambda: railride.simulate(coach, track, speed_kmh="250")),
        ("duration_s", lambda: railride.simulate(coach, track, 250, duration_s="10")),
        ("seed", lambda: railride.simulate(coach, track, 250, seed=1.5)),
        ("channels", lambda: railride.simulate(coach, track, 250, channels="centre_az_m_s2")),
        ("vehicle", lambda: railride.simulate(coach_path, track, 250)),
        ("speed_kmh", lambda: railride.spectrum(coach, track, "250")),
        ("linearise", lambda: railride.spectrum(coach, track, 250, linearise="yes")),
        ("speeds", lambda: railride.sweep(coach, track, speeds=["a", "b"])),
        ("variants", lambda: railride.sweep(coach, track, variants=[1, 2])),
        ("seeds", lambda: railride.sweep(coach, track, seeds="2")),
        ("signal", lambda: railride.comfort("abc", 500)),
        ("fs", lambda: railride.comfort(Z, "500")),
        ("axis", lambda: railride.comfort(Z, 500, axis=3)),
        ("x", lambda: railride.comfort_xyz(["a"] * 10, Z, Z, 500)),
        ("fs", lambda: railride.comfort_file("rec.csv", fs="500")),
        ("path", lambda: railride.comfort_file(3)),
        ("response_at_m", lambda: coach.frf("13", force_at_m=13.0)),
        ("force_at_m", lambda: coach.frf(13.0, force_at_m="13")),
        ("points", lambda: coach.frf(13.0, speed_kmh=200.0, points=20.5)),
        ("index", lambda: coach.mode_shape("1", [1.0])),
        ("speed_kmh", lambda: coach.state_space("200")),
        ("length_m", lambda: track.profile("100")),
        ("variant", lambda: railride.Vehicle(coach_path, variant=3)),
        ("path", lambda: railride.Track(None)),
    ]


def test_wrong_types_raise_type_error_naming_the_argument(coach, track, coach_path):
    for arg, call in type_cases(coach, track, coach_path):
        raises(TypeError, arg, call)


def test_wrong_shapes_raise_value_error_naming_the_argument(coach, track):
    two_d = np.zeros((2, 3000))
    for arg, call in [
        ("signal", lambda: railride.comfort(two_d, 500)),
        ("z", lambda: railride.comfort_xyz(Z, Z, two_d, 500)),
        ("speeds", lambda: railride.sweep(coach, track, speeds=[[100, 200]], method="spectral")),
        ("x_m", lambda: coach.mode_shape(0, np.zeros((2, 2)))),
        ("eta_m", lambda: coach.state_space(200.0).rest_state(np.zeros((2, 2)))),
    ]:
        msg = raises(ValueError, arg, call)
        assert "1-D" in msg, msg


# The library's field for each Python argument the CLI calls by a flag: the CLI's message is
# the same text with `command line: field `--flag`` for `options: field `arg``.
CLI_FLAGS = {
    "speed_kmh": "--speed",
    "speeds": "--speeds",
    "duration_s": "--duration",
    "sample_rate_hz": "--sample-rate",
    "fs": "--sample-rate",
    "variant": "--variant",
    "variants": "--variants",
    "response_at_m": "--response-at",
    "force_at_m": "--force-at",
    "length_m": "--length",
    "integrator": "--integrator",
    "seeds": "--seeds",
}


def as_cli(message):
    prefix = "options: field `"
    if not message.startswith(prefix):
        return message
    field, rest = message[len(prefix):].split("`", 1)
    return f"command line: field `{CLI_FLAGS.get(field, field)}`{rest}"


def test_invalid_values_name_the_argument_with_the_cli_rule(cli, coach, track, coach_path, track_path, tmp_path):
    """Invalid values raise ValueError naming the Python argument; the rest of the message is
    the CLI's for the same value."""
    cases = [
        ("variant", lambda: railride.Vehicle(coach_path, variant="bars-99hz"),
         ["modes", coach_path, "--variant", "bars-99hz"]),
        ("none.toml", lambda: railride.Vehicle(str(tmp_path / "none.toml")),
         ["modes", str(tmp_path / "none.toml")]),
        ("speed_kmh", lambda: railride.simulate(coach, track, -5, duration_s=10),
         ["simulate", coach_path, track_path, "--speed", "-5", "--duration", "10"]),
        ("duration_s", lambda: railride.simulate(coach, track, 100, duration_s=3),
         ["simulate", coach_path, track_path, "--speed", "100", "--duration", "3"]),
        ("sample_rate_hz", lambda: railride.simulate(coach, track, 100, duration_s=10, sample_rate_hz=300),
         ["simulate", coach_path, track_path, "--speed", "100", "--duration", "10", "--sample-rate", "300"]),
        ("integrator", lambda: railride.simulate(coach, track, 100, duration_s=10, integrator="euler"),
         ["simulate", coach_path, track_path, "--speed", "100", "--duration", "10", "--integrator", "euler"]),
        ("response_at_m", lambda: coach.frf(40.0, force_at_m=13.0),
         ["frf", coach_path, "--response-at", "40", "--force-at", "13"]),
        ("speeds", lambda: railride.sweep(coach, track, speeds="100:50:10", method="spectral"),
         ["sweep", coach_path, track_path, "--speeds", "100:50:10", "--method", "spectral"]),
        ("speeds", lambda: railride.sweep(coach, track, speeds=[-100.0], method="spectral"),
         ["sweep", coach_path, track_path, "--speeds", "-100", "--method", "spectral"]),
        ("variants", lambda: railride.sweep(coach, track, speeds="100:200:50", variants="base,nope", method="spectral"),
         ["sweep", coach_path, track_path, "--speeds", "100:200:50", "--variants", "base,nope", "--method", "spectral"]),
        ("length_m", lambda: track.profile(-1.0),
         ["track", track_path, "--length", "-1"]),
    ]
    for arg, call, args in cases:
        msg = raises(ValueError, arg, call)
        theirs = cli.error(*args)
        if theirs.startswith("command line: field"):
            assert as_cli(msg) == theirs, (args, msg)


def test_signal_errors_name_fs_and_the_signals(tmp_path):
    short = tmp_path / "short.csv"
    with open(short, "w") as f:
        f.write("az\n" + "0.0\n" * 1000)
    raises(ValueError, "5-s comfort block", lambda: railride.comfort_file(short, z="az", fs=500))
    raises(ValueError, "`signal`", lambda: railride.comfort(np.zeros(100), 500))
    raises(ValueError, "`fs` = 100", lambda: railride.comfort(np.zeros(10000), 100))
    raises(ValueError, "z, y, x", lambda: railride.comfort_xyz(np.zeros(100), np.zeros(100), np.zeros(100), 500))
    raises(ValueError, "`axis` = w", lambda: railride.comfort(np.zeros(10000), 500, axis="w"))
    raises(ValueError, "`fs`", lambda: railride.comfort_file(short, z="az", fs=-1.0))


def test_other_value_errors(coach, track):
    raises(ValueError, "channels", lambda: railride.simulate(coach, track, 100, duration_s=6, channels=["nope"]))
    raises(ValueError, "seeds", lambda: railride.sweep(coach, track, seeds=0))
    raises(ValueError, "jobs", lambda: railride.sweep(coach, track, jobs=0))
    raises(ValueError, "force_at_m/speed_kmh", lambda: coach.frf(13.0))
    raises(ValueError, "index", lambda: coach.mode_shape(999, [1.0]))
    raises(ValueError, "outputs", lambda: coach.state_space(200.0, outputs=["roof"]))
    raises(ValueError, "speed_kmh", lambda: coach.state_space(-1.0))
    raises(ValueError, "eta_m", lambda: coach.state_space(200.0).rest_state([0.0]))
    raises(ValueError, "spacing_m", lambda: track.profile(100.0, spacing_m=0.0))
