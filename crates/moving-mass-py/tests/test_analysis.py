"""simulate, modal and tune equal the CLI's JSON/CSV for the same scenario, to the last bit.

Both sides print floats as the shortest text that reads back to the same f64 (Rust's
formatting, serde_json), so parsing the CLI's files gives the exact values: every comparison
here is `==` (tolerance 0)."""

import csv
import math
import json

import numpy as np
import pytest

import moving_mass as mm


def scenario_file(tmp_path, s, name="s.toml"):
    path = tmp_path / name
    path.write_text(s.to_toml())
    return path


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {h: [r[j] for r in body] for j, h in enumerate(header)}


@pytest.mark.parametrize("name", ["example1", "midspan-stop"])
def test_simulate_equals_the_cli(cli, tmp_path, name):
    s = mm.Scenario.example(name)
    s["profile.residual_time"] = 0.5
    out = tmp_path / "out"
    cli("simulate", scenario_file(tmp_path, s), "--out", out)
    r = mm.simulate(s)
    assert r.summary == json.loads((out / "summary.json").read_text())
    columns = read_csv_columns(out / "timeseries.csv")
    assert list(r.timeseries) == list(columns)
    for key, text in columns.items():
        a = r.timeseries[key]
        assert a.dtype == np.float64 and a.shape == (len(text),)
        assert np.array_equal(a, np.array([float(v) for v in text])), key


def test_modal_equals_the_cli(cli, tmp_path):
    s = mm.Scenario.example("midspan-stop")
    path = scenario_file(tmp_path, s)
    assert mm.modal(s, positions=7, modes=4) == json.loads(
        cli("modal", path, "--positions", 7, "--modes", 4, "--json").stdout
    )
    assert mm.modal(s) == json.loads(cli("modal", path, "--json").stdout)
    assert mm.modal(s, positions=5, modes=2, axial=True) == json.loads(
        cli("modal", path, "--positions", 5, "--modes", 2, "--axial", "--json").stdout
    )
    at = mm.modal(s, positions=[2.5], modes=2)
    assert at == json.loads(cli("modal", path, "--at", 2.5, "--modes", 2, "--json").stdout)


def test_modal_arguments_are_input_errors():
    s = mm.Scenario.example("midspan-stop")
    with pytest.raises(mm.InputError) as e:
        mm.modal(s, positions=1)
    assert e.value.field == "positions"
    with pytest.raises(mm.InputError) as e:
        mm.modal(s, modes=0)
    assert e.value.field == "modes"
    with pytest.raises(mm.InputError) as e:
        mm.modal(s, positions=[11.0])
    assert e.value.field == "position"


def coarse():
    """A small continuous scenario for tune: n_fe = 10, a short residual window."""
    s = mm.Scenario.example("midspan-stop")
    s["beam.elements"] = 10
    s["profile.residual_time"] = 1.0
    return s


def test_tune_equals_the_cli(cli, tmp_path):
    s = coarse()
    out = tmp_path / "tune"
    p = cli("tune", scenario_file(tmp_path, s), "--kinds", "trapezoidal", "--json", "--out", out)
    rec = mm.tune(s, kinds=["trapezoidal"])
    recommended = rec.pop("recommended_toml")
    assert rec == json.loads(p.stdout)
    assert rec["recommended"] is not None
    cli_toml = (out / "recommended.toml").read_text()
    # The CLI's file is a comment header and then the input file edited (comments and number
    # formats kept) to hold the same scenario.
    assert cli_toml.startswith("# moving-mass tune")
    assert mm.Scenario.from_toml(recommended) == mm.Scenario.from_toml(cli_toml)


def test_tune_arguments_are_input_errors():
    with pytest.raises(mm.InputError) as e:
        mm.tune(coarse(), kinds=["zigzag"])
    assert e.value.field == "kinds"
    with pytest.raises(mm.InputError) as e:
        mm.tune(coarse(), kinds=["trapezoidal"], threads=0)
    assert e.value.field == "threads"


def test_table_profile_file_is_read_beside_the_scenario(cli, tmp_path, monkeypatch):
    # 31 samples of a cycloid from 0 to 5 m over 3 s, in a CSV file beside the scenario.
    rows = ["time_s,position_m"]
    for i in range(31):
        t = 3.0 * i / 30
        rows.append(f"{t!r},{5.0 * (t / 3.0 - math.sin(2 * math.pi * t / 3.0) / (2 * math.pi))!r}")
    (tmp_path / "drive.csv").write_text("\n".join(rows) + "\n")
    d = mm.Scenario.example("midspan-stop").to_dict()
    d["profile"] = {"kind": "table", "file": "drive.csv", "residual_time": 1.0}
    path = tmp_path / "table.toml"
    path.write_text(mm.Scenario.from_dict(d).to_toml())
    monkeypatch.chdir("/")  # the file is found beside the scenario, not in the working directory
    s = mm.Scenario.load(path)
    assert s["profile.kind"] == "table"
    out = tmp_path / "out"
    cli("simulate", path, "--out", out)
    assert mm.simulate(s).summary == json.loads((out / "summary.json").read_text())


def test_tune_under_drive_limits_equals_the_cli(cli, tmp_path):
    # The crane girder with the modal scheme, t_m = 14 s (the time-optimal move under
    # V = 1 m/s, A = 0.5 m/s², J = 5 m/s³ takes 12.1 s): the `limits` kind searches the
    # time-optimal move with its phases shaped apart, one row per shaper family, all within
    # the limits, and Python's report is the CLI's.
    s = mm.Scenario.example("crane-clamped")
    s["solver.scheme"] = "modal"
    out = tmp_path / "tune"
    p = cli(
        "tune", scenario_file(tmp_path, s), "--kinds", "limits", "--move-time", "14",
        "--max-velocity", "1", "--max-acceleration", "0.5", "--max-jerk", "5",
        "--json", "--out", out,
    )
    drive = {"max_velocity": 1.0, "max_acceleration": 0.5, "max_deceleration": 0.5, "max_jerk": 5.0}
    rec = mm.tune(s, kinds=["limits"], move_time=14.0, drive=drive)
    rec.pop("recommended_toml")
    assert rec == json.loads(p.stdout)
    searched = [r for r in rec["rows"] if isinstance(r["role"], dict)]
    assert [r["label"] for r in searched] == ["phased-zv", "phased-zvd", "phased-ei"]
    for r in searched:
        assert r["within_drive"] is True
        assert r["design"]["kind"] == "phase-shaped"
        assert r["move_time_s"] == 14.0
    assert rec["rows"][rec["recommended"]]["label"].startswith("phased-")


def test_payload_options_need_a_payload():
    # The sway objective and bound name their option when the scenario has no [payload];
    # a rope range outside (0, 10] names its option too.
    for options, field in [
        ({"objective": "sway"}, "objective"),
        ({"max_residual": 1e-3, "max_sway": 0.01}, "max_sway"),
        ({"rope_range": (0.0, 1.0)}, "rope_range"),
    ]:
        with pytest.raises(mm.InputError) as e:
            mm.tune(coarse(), kinds=["trapezoidal"], **options)
        assert e.value.field == field, options
