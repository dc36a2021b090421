"""Scenarios: examples, reading, key paths, writing, errors."""

import pytest

import moving_mass as mm


def test_examples_are_the_clis(cli):
    listed = [line.split()[0] for line in cli("example").stdout.splitlines() if line.strip()]
    assert mm.examples() == listed


def test_example_text_is_the_clis(cli):
    for name in mm.examples():
        assert mm.Scenario.example(name) == mm.Scenario.from_toml(cli("example", name).stdout)


def test_get_and_set_key_paths():
    s = mm.Scenario.example("midspan-stop")
    assert s["beam.length"] == 10.0
    assert s["profile.kind"] == "trapezoidal"
    assert isinstance(s["beam.elements"], int)
    s["profile.decel_time"] = 0.5
    assert s["profile.decel_time"] == 0.5
    s["profile.decel_time"] = 1  # an int where a float is expected
    assert s["profile.decel_time"] == 1.0
    s["solver.scheme"] = "nodal"
    assert s["solver.scheme"] == "nodal"


def test_round_trips():
    s = mm.Scenario.example("table2-shaped")
    assert mm.Scenario.from_toml(s.to_toml()) == s
    assert mm.Scenario.from_dict(s.to_dict()) == s
    c = s.copy()
    c["load.mass"] = 100.0
    assert s["load.mass"] == 70.0 and c != s


def test_load_reads_a_file(tmp_path):
    s = mm.Scenario.example("example1")
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    assert mm.Scenario.load(path) == s
    assert mm.Scenario.load(str(path)) == s


def test_unknown_key_is_an_input_error():
    s = mm.Scenario.example("example1")
    with pytest.raises(mm.InputError) as e:
        s["beam.lenght"] = 3.0
    assert e.value.field == "beam.lenght"
    assert isinstance(e.value, ValueError)
    with pytest.raises(mm.InputError) as e:
        s["beam.nothing"]
    assert e.value.field == "beam.nothing"


def test_unknown_example_is_an_input_error():
    with pytest.raises(mm.InputError) as e:
        mm.Scenario.example("nope")
    assert e.value.field == "example"
    assert "example1" in str(e.value)


def test_wrong_value_type_is_an_input_error():
    s = mm.Scenario.example("example1")
    with pytest.raises(mm.InputError) as e:
        s["beam.length"] = [1.0]
    assert e.value.field == "beam.length"
    with pytest.raises(mm.InputError):
        s["beam.length"] = True


def test_invalid_value_raises_the_clis_line(cli, tmp_path):
    s = mm.Scenario.example("midspan-stop")
    s["profile.decel_time"] = -0.5
    with pytest.raises(mm.InputError) as e:
        mm.simulate(s)
    assert e.value.field == "profile.decel_time"
    path = tmp_path / "bad.toml"
    path.write_text(s.to_toml())
    p = cli("simulate", path, check=False)
    assert p.returncode == 2
    # The CLI's line is the same, located in its file: `error: FILE:LINE: <message>`.
    line = p.stderr.strip()
    assert line.startswith(f"error: {path}:") and line.endswith(f": {e.value}"), line


def test_exception_classes():
    assert issubclass(mm.InputError, ValueError)
    assert issubclass(mm.NumericalError, RuntimeError)
