"""Every command a function: the new functions against the command line's
files, the measurement forms, the gridded sweep, progress, the reused
thread pools, errors in Python's terms and the stubs' signatures."""

import inspect
import json
import math

import numpy as np
import pytest

import twotail
from twotail import _native

from test_twotail import assert_same_columns, read_csv, without_produced_by

INDENT_CURVES = ["data/indentation/synthetic_01.csv", "data/indentation/synthetic_02.csv"]


# The new functions, bit for bit the command line's -------------------------------


def test_compare_equals_the_cli(cli, tmp_path):
    done = cli("compare", "--models", "steady", "--out", "c", cwd=tmp_path)
    theirs = json.loads((tmp_path / "c" / "compare.json").read_text())
    ours = twotail.compare(models="steady")
    tables = {n: ours.pop(n) for n in ("compare_reversals", "compare_speeds")}
    assert without_produced_by(ours) == without_produced_by(theirs), done.stdout
    for name, table in tables.items():
        assert_same_columns(table, read_csv(tmp_path / "c" / f"{name}.csv"))


def test_discriminate_equals_the_cli(cli, tmp_path):
    quick = ("--sets", "quick", "--geometry", "fixed-long", "--fluid", "unbounded", "--no-loo")
    done = cli("discriminate", *quick, "--out", "d", cwd=tmp_path)
    theirs = json.loads((tmp_path / "d" / "discriminate.json").read_text())
    seen = []
    ours = twotail.discriminate(
        sets=["radius_um", ["radius_um", "magnetic_moment_a_m2"]],
        geometry=["fixed-long"],
        fluid="unbounded",
        leave_one_out=False,
        progress=lambda done, total: seen.append((done, total)),
    )
    assert without_produced_by(ours) == without_produced_by(theirs), done.stdout
    assert [f["data"] for f in ours["variants"][0]["fits"]] == ["reversals", "speeds"] + ["joint"] * 3
    assert seen[-1] == (2, 2)
    with pytest.raises(ValueError, match="sets"):
        twotail.discriminate(sets="radius_um+ratio")


def test_indent_equals_the_cli(cli, tmp_path, repo):
    curves = [repo / c for c in INDENT_CURVES]
    cli("indent", "--curve", *curves, "--out", "m.csv", "--robot-out", "r.json", cwd=tmp_path)
    ours = twotail.indent(curves)
    theirs = read_csv_without_file(tmp_path / "m.csv")
    assert_same_columns({k: ours[k] for k in theirs}, theirs)
    assert ours["robot"] == json.loads((tmp_path / "r.json").read_text())
    assert len(ours["file"]) == 2
    assert twotail.indent(curves[0], tip="berkovich")["youngs_modulus_pa"].shape == (1,)


def read_csv_without_file(path):
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0][1:]
    return {n: [float(r[c + 1]) for r in rows[1:]] for c, n in enumerate(header)}


def test_coils_equals_the_cli(cli, tmp_path):
    done = cli("coils", "--layout", "air-core-compact", "--time-s", "0.1", cwd=tmp_path)
    assert twotail.coils("air-core-compact", time_s=0.1) == json.loads(done.stdout)
    assert twotail.coils() == json.loads(cli("coils", cwd=tmp_path).stdout)


def test_field_map_is_the_field_over_its_plane():
    m = twotail.field_map(extent_mm=20.0, resolution=5, time_s=0.1)
    np.testing.assert_allclose(m["x_mm"], [-20.0, -10.0, 0.0, 10.0, 20.0], atol=1e-12)
    assert m["b_mt"].shape == (5, 5, 3)
    points = [[x, y, 0.0] for y in m["y_mm"] for x in m["x_mm"]]
    b, _ = twotail.field(points, time_s=0.1)
    outside = ~np.isnan(m["b_mt"].reshape(-1, 3)[:, 0])  # NaN inside a winding
    assert outside.sum() > 10
    np.testing.assert_allclose(m["b_mt"].reshape(-1, 3)[outside], b[outside], rtol=1e-9, atol=1e-12)
    assert set(twotail.field_map(plane="xz", resolution=3)) == {"x_mm", "z_mm", "b_mt"}


def test_design_steer_equals_the_cli(cli, tmp_path):
    cli("design", "steer", "--ratio", "1.2:2:4", "--short-um", "150:250:3", "--out", "d", cwd=tmp_path)
    theirs = json.loads((tmp_path / "d" / "design_steering.json").read_text())
    ours = twotail.design_steer("1.2:2:4", [150.0, 200.0, 250.0])
    assert ours["pairs"] == theirs["pairs"]
    assert_same_columns(ours["design_steering"], read_csv(tmp_path / "d" / "design_steering.csv"))
    assert ours["job"] == "steer"


def test_merge_joins_the_cli_shards(cli, tmp_path):
    grid = ["--ratio", "1.2,1.5", "--freq", "1:20:7", "--no-plot", "--parts", "p", "--chunk-size", "3"]
    for k in range(2):
        cli("sweep", *grid, "--shard", f"{k}/2", "--out", "s.csv", cwd=tmp_path)
    lines = twotail.merge(tmp_path / "p", tmp_path / "merged.csv")
    assert "merged.csv" in lines
    cli("sweep", *grid[:4], "--no-plot", "--out", "whole.csv", cwd=tmp_path)
    assert (tmp_path / "merged.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()


def test_set_changes_the_robot_as_the_cli_does(cli, tmp_path):
    cli("sweep", "--ratio", "1.5", "--freq", "2,9", "--set", "tails.radius_um=2.5", "--no-plot", cwd=tmp_path)
    ours = twotail.sweep([1.5], [2.0, 9.0], set={"tails.radius_um": 2.5})
    assert_same_columns(ours, read_csv(tmp_path / "figure2a.csv"))
    assert twotail.robot(set={"radius_um": 2.5})["tails"]["radius_um"] == 2.5
    with pytest.raises(ValueError, match="set"):
        twotail.sweep([1.5], [2.0], set={"tails.radius_mm": 2.5})
    with pytest.raises(ValueError, match="set"):
        twotail.design_reversal(5.0, set={"tails.ratio": 1.5})


# Measurements in every form ------------------------------------------------------------


def figure6_columns(repo):
    """The shipped Figure 6 table's columns (NaN for an empty cell or none)."""
    lines = (repo / "data" / "experiments" / "figure6_reversals.csv").read_text().splitlines()
    rows = [line.split(",") for line in lines if line and not line.startswith("#")]
    cell = lambda v: math.nan if v in ("", "none") else float(v)
    return {name: [cell(r[c]) for r in rows[1:]] for c, name in enumerate(rows[0])}


def test_fit_takes_measurements_in_every_form(repo, tmp_path):
    columns = figure6_columns(repo)
    path = repo / "data" / "experiments" / "figure6_reversals.csv"
    names = list(columns)
    rows = list(zip(*columns.values()))
    structured = np.array(rows, dtype=[(n, "f8") for n in names])
    forms = {"dict": columns, "rows": rows, "structured": structured}
    try:
        import pandas

        forms["dataframe"] = pandas.DataFrame(columns)
    except ImportError:
        pass
    expected = twotail.fit(reversals=path, leave_one_out=False)
    for form, value in forms.items():
        got = twotail.fit(reversals=value, leave_one_out=False)
        assert got["fitted"] == expected["fitted"], form
        assert "rows given in memory" in json.dumps(got["produced_by"]), form
    assert twotail.fit(leave_one_out=False)["fitted"] == expected["fitted"]


def test_dataframes_are_measurements_when_pandas_is_there(repo):
    pandas = pytest.importorskip("pandas")
    frame = pandas.DataFrame(figure6_columns(repo))
    assert twotail.fit(reversals=frame, leave_one_out=False)["fitted"]


def test_uncertainty_takes_groups_as_rows(cli, tmp_path, repo):
    group = repo / "examples" / "inputs" / "group_1.48.csv"
    args = ["--vary", "radius_um=2.2:0.1", "--samples", "30", "--groups", group]
    cli("uncertainty", *args, "--out", "u", cwd=tmp_path)
    theirs = json.loads((tmp_path / "u" / "summary.json").read_text())
    ours = twotail.uncertainty("radius_um=2.2:0.1", groups=[(1.48, 0.08, 5.4, 0.7)], samples=30)
    assert ours["runs"] == theirs["runs"]
    by_path = twotail.uncertainty("radius_um=2.2:0.1", groups=group, samples=30)
    assert_same_columns(ours["samples"], {k: v.tolist() for k, v in by_path["samples"].items()})


def test_bad_measurements_name_their_argument():
    with pytest.raises(ValueError, match=r"^reversals: row 2: reversal_hz = -1 is out of range"):
        twotail.fit(reversals={"ratio": [1.5, 1.6], "reversal_hz": [4.0, -1.0], "sd_hz": [0.5, 0.5]})
    with pytest.raises(ValueError, match="reversals"):
        twotail.fit(reversals={"ratio": [1.5], "sd_hz": [0.5]})
    with pytest.raises(TypeError, match="reversals"):
        twotail.fit(reversals={"ratio": ["1.5"], "reversal_hz": [4.0], "sd_hz": [0.5]})
    with pytest.raises(ValueError, match="speeds"):
        twotail.fit(speeds=[(1.5, 2.0)])


# The gridded sweep ------------------------------------------------------------------------


def test_a_sweep_is_a_grid_and_its_flat_columns():
    s = twotail.sweep([1.25, 1.5, 2.0], "1:20:11")
    assert s.ratio.tolist() == [1.25, 1.5, 2.0]
    np.testing.assert_array_equal(s.freq, np.unique(s["frequency_hz"]))
    v = s.grid("velocity_um_s")
    assert v.shape == (3, 11)
    np.testing.assert_array_equal(v[1], s["velocity_um_s"][11:22])
    np.testing.assert_array_equal(s.grid("ratio")[:, 0], s.ratio)
    assert len(s["ratio"]) == 33  # the flat CSV columns stay


def test_a_sweep_converts_to_pandas_and_xarray():
    s = twotail.sweep([1.5, 2.0], [2.0, 9.0])
    pandas = pytest.importorskip("pandas")
    assert isinstance(s.to_pandas(), pandas.DataFrame)
    xarray = pytest.importorskip("xarray")
    ds = s.to_xarray()
    assert isinstance(ds, xarray.Dataset)
    assert ds["velocity_um_s"].sel(ratio=2.0, frequency_hz=9.0).item() == s.grid("velocity_um_s")[1, 1]


# Progress and pools --------------------------------------------------------------------------


def test_progress_counts_up_to_the_total():
    calls = []
    twotail.sweep("1:2:40", "1:20:300", threads=1, progress=lambda done, total: calls.append((done, total)))
    assert calls, "no progress reported"
    done = [d for d, _ in calls]
    assert done == sorted(done) and len(set(done)) == len(done)
    assert calls[-1] == (12000, 12000)
    assert {t for _, t in calls} == {12000}


def test_a_notebook_gets_a_tqdm_bar_by_default(monkeypatch):
    import sys
    import types

    bars = []

    class FakeBar:
        def __init__(self, total, **_):
            self.total, self.n, self.closed = total, 0, False
            bars.append(self)

        def update(self, n):
            self.n += n

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "tqdm.auto", types.SimpleNamespace(tqdm=FakeBar))
    monkeypatch.setattr(twotail._convert, "_in_notebook", lambda: True)
    twotail.sweep("1:2:40", "1:20:300", threads=1)
    assert len(bars) == 1 and bars[0].n == bars[0].total == 12000 and bars[0].closed
    twotail.sweep([1.5], [2.0], progress=False)
    assert len(bars) == 1
    monkeypatch.setattr(twotail._convert, "_in_notebook", lambda: False)
    twotail.sweep("1:2:40", "1:20:300", threads=1)
    assert len(bars) == 1  # outside a notebook, no bar unless asked
    twotail.sweep("1:2:40", "1:20:300", threads=1, progress=True)
    assert len(bars) == 2


def test_a_progress_error_stops_the_call():
    def broken(done, total):
        raise RuntimeError("from the callback")

    with pytest.raises(RuntimeError, match="from the callback"):
        twotail.sweep("1:2:40", "1:20:300", threads=1, progress=broken)


def test_calls_with_one_thread_count_reuse_one_pool():
    before = _native.study("pools_built", {})
    twotail.sweep([1.5], [2.0], threads=3)
    after_first = _native.study("pools_built", {})
    for _ in range(3):
        twotail.sweep([1.5], [2.0], threads=3)
        twotail.reversal([1.5], [2.0, 9.0], threads=3)
    assert after_first - before <= 1
    assert _native.study("pools_built", {}) == after_first


# Errors in Python's terms -------------------------------------------------------------------


@pytest.mark.parametrize("threads", [-1, 10**30, 2**64])
def test_out_of_range_integers_are_value_errors_naming_the_argument(threads):
    with pytest.raises(ValueError, match=r"threads = .* \[1, 1024\]"):
        twotail.sweep([1.5], [2.0], threads=threads)
    with pytest.raises(ValueError, match="samples"):
        twotail.uncertainty("radius_um=2.2:0.1", samples=threads)


def test_booleans_and_strings_are_not_numbers():
    with pytest.raises(TypeError, match="threads"):
        twotail.sweep([1.5], [2.0], threads=True)
    with pytest.raises(TypeError, match="ratio"):
        twotail.sweep(["1.5"], [2.0])
    with pytest.raises(TypeError, match="freq"):
        twotail.sweep([1.5], [True])
    with pytest.raises(TypeError, match="freq"):
        twotail.simulate(freq="5")
    with pytest.raises(TypeError, match="target_hz"):
        twotail.design_reversal(True)
    with pytest.raises(TypeError, match="leave_one_out"):
        twotail.fit(leave_one_out=1)
    with pytest.raises(TypeError, match="vary"):
        twotail.uncertainty(vary=3)
    with pytest.raises(TypeError, match="segments"):
        twotail.sweep([1.5], [2.0], segments=2.0)
    with pytest.raises(TypeError, match="points_mm"):
        twotail.field([["0", "0", "0"]])


def test_errors_speak_of_the_arguments_given():
    with pytest.raises(ValueError, match=r"^freq"):
        twotail.sweep([1.5], "1:20")
    bad = twotail.default_robot()
    bad["tails"]["radius_mm"] = 2.0
    with pytest.raises(ValueError, match="radius_mm") as e:
        twotail.sweep([1.5], [2.0], robot=bad)
    assert "line 1" not in str(e.value) and "column" not in str(e.value)
    with pytest.raises(ValueError, match=r"\(60, 15, 0\) mm lies in \(or on\) the winding of coil A"):
        twotail.field([[60.0, 15.0, 0.0]], winding="pack")
    with pytest.raises(ValueError, match="robot.*figure6.*shipped"):
        twotail.sweep([1.5], [2.0], robot="figure6")


# Documents and stubs -------------------------------------------------------------------------


def test_help_states_the_defaults():
    assert twotail.__doc__.startswith("twotail: soft, magnetically driven")
    field = inspect.signature(twotail.field)
    assert field.parameters["swing_rad"].default is None
    assert "default pi/4" in twotail.field.__doc__
    for name in twotail.__all__:
        f = getattr(twotail, name)
        assert f.__doc__ and "{" not in f.__doc__.split("\n")[0], name


def test_every_function_has_a_stub():
    import pathlib

    stub = (pathlib.Path(twotail.__file__).parent / "__init__.pyi").read_text()
    for name in twotail.__all__:
        assert f"def {name}(" in stub or f"{name} as {name}" in stub, name
    assert (pathlib.Path(twotail.__file__).parent / "py.typed").exists()
    assert math.isfinite(1.0)
