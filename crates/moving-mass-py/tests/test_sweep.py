"""sweep equals the CLI's results.csv for the same scenario and grid, to the last bit."""

import csv

import numpy as np
import pytest

import moving_mass as mm


def small():
    """table2-unshaped with n_fe = 20: a fast nodal scenario."""
    s = mm.Scenario.example("table2-unshaped")
    s["beam.elements"] = 20
    return s


def read_results(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


TD = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 1.6]  # t_a = t_d = 1.6 s exceeds t_m = 3 s: a failed point


def test_sweep_equals_the_cli(cli, tmp_path):
    s = small()
    path = tmp_path / "s.toml"
    path.write_text(s.to_toml())
    out = tmp_path / "sweep"
    p = cli(
        "sweep", path, "--vary", "profile.decel_time=" + ",".join(map(str, TD)),
        "--tie", "profile.accel_time=profile.decel_time", "--out", out, "--quiet", check=False,
    )
    assert p.returncode == 3, p.stderr  # one point failed
    t = mm.sweep(s, vary={"profile.decel_time": np.array(TD)},
                 tie={"profile.accel_time": "profile.decel_time"})
    header, rows = read_results(out / "results.csv")
    assert list(t) == header
    for j, name in enumerate(header):
        text = [r[j] for r in rows]
        col = t[name]
        if isinstance(col, np.ndarray):
            assert col.dtype == np.float64
            expected = np.array([float(v) if v else np.nan for v in text])
            assert np.array_equal(col, expected, equal_nan=True), name
        else:
            assert col == text, name
    assert t["error"][-1] != "" and all(e == "" for e in t["error"][:-1])


def test_threads_do_not_change_the_numbers():
    s = small()
    vary = {"profile.decel_time": TD[:4], "load.mass": [50.0, 70.0]}
    one = mm.sweep(s, vary=vary, threads=1)
    two = mm.sweep(s, vary=vary, threads=2)
    assert list(one) == list(two)
    for k in one:
        if isinstance(one[k], np.ndarray):
            assert np.array_equal(one[k], two[k], equal_nan=True), k
        else:
            assert one[k] == two[k]
    # The first key varies fastest.
    assert list(one["profile.decel_time"][:4]) == TD[:4]
    assert list(one["load.mass"]) == [50.0] * 4 + [70.0] * 4


def test_bad_sweep_input_is_an_input_error():
    with pytest.raises(mm.InputError) as e:
        mm.sweep(small(), vary={"beam.nothing": [1.0]})
    assert "beam.nothing" in e.value.field
    with pytest.raises(mm.InputError) as e:
        mm.sweep(small(), vary={"profile.decel_time": [0.1]}, tie={"profile.accel_time": "2 *"})
    assert "profile.accel_time" in e.value.field
