"""The Python module against the command-line tool, digit for digit, and
its errors, inputs and interruption."""

import csv
import json
import math
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import twotail


def read_csv(path):
    """A CSV as a dict of float lists (an empty cell is NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {
        name: [float(r[c]) if r[c] != "" else math.nan for r in body]
        for c, name in enumerate(header)
    }


def assert_same_columns(ours, theirs):
    """Same column names in the same order and the same values, bit for bit."""
    assert list(ours) == list(theirs)
    for name, values in theirs.items():
        got = ours[name]
        assert isinstance(got, np.ndarray) and got.dtype == np.float64, name
        assert len(got) == len(values), name
        for a, b in zip(got.tolist(), values):
            assert (math.isnan(a) and math.isnan(b)) or a == b, (name, a, b)


def test_sweep_equals_the_cli_csv_to_the_last_digit(cli, tmp_path):
    cli("sweep", "--ratio", "1.1:2:7", "--freq", "1:20:11", "--no-plot", cwd=tmp_path)
    theirs = read_csv(tmp_path / "figure2a.csv")
    ours = twotail.sweep("1.1:2:7", "1:20:11")
    assert_same_columns(ours, theirs)
    assert len(ours["velocity_um_s"]) == 77


def test_the_default_grid_is_the_cli_default(cli, tmp_path):
    cli("sweep", "--no-plot", cwd=tmp_path)
    assert_same_columns(twotail.sweep(), read_csv(tmp_path / "figure2a.csv"))


def test_lists_arrays_and_text_give_the_same_sweep():
    ratios, freqs = [1.25, 1.5, 2.0], [1.0, 4.0, 9.0]
    from_lists = twotail.sweep(ratios, freqs)
    from_arrays = twotail.sweep(np.array(ratios), np.asarray(freqs))
    from_tuples = twotail.sweep(tuple(ratios), tuple(freqs), threads=1)
    from_text = twotail.sweep("1.25,1.5,2", "1,4,9")
    for other in (from_arrays, from_tuples, from_text):
        for name in from_lists:
            np.testing.assert_array_equal(from_lists[name], other[name])


def test_the_physics_comes_through(cli):
    # Below the reversal the long tail pushes (+x), above it the short one.
    s = twotail.sweep([1.5], [2.0, 10.0])
    assert s["velocity_um_s"][0] > 0 > s["velocity_um_s"][1]


def test_reversal_equals_the_cli_and_marks_none_with_nan(cli, tmp_path):
    cli("reversal", "--ratio", "1,1.5,2", "--freq", "1:20:20", "--out", "r.csv", cwd=tmp_path)
    theirs = read_csv(tmp_path / "r.csv")
    ours = twotail.reversal([1.0, 1.5, 2.0], "1:20:20")
    assert_same_columns(ours, theirs)
    assert math.isnan(ours["reversal_hz"][0])  # equal tails never reverse
    assert 4.0 < ours["reversal_hz"][1] < 4.8


def test_the_euler_bernoulli_beam_and_a_shipped_robot(cli, tmp_path):
    cli(
        "reversal", "--ratio", "1.5", "--config", tmp_path / "r5.json",
        "--beam", "euler-bernoulli", "--out", "r.csv", cwd=tmp_path, check=False,
    )  # (only to prove a missing file is the CLI's error too)
    robot = twotail.named_robot("figure5")
    (tmp_path / "figure5.json").write_text(json.dumps(robot))
    cli(
        "reversal", "--ratio", "1.5,2", "--config", "figure5.json",
        "--beam", "euler-bernoulli", "--out", "r.csv", cwd=tmp_path,
    )
    ours = twotail.reversal([1.5, 2.0], robot="figure5", beam="euler-bernoulli")
    assert_same_columns(ours, read_csv(tmp_path / "r.csv"))
    by_dict = twotail.reversal([1.5, 2.0], robot=robot, beam="euler-bernoulli")
    np.testing.assert_array_equal(ours["reversal_hz"], by_dict["reversal_hz"])


def test_the_nonlocal_hydrodynamics(cli, tmp_path):
    cli(
        "reversal", "--ratio", "1.5", "--hydro", "nonlocal", "--out", "r.csv",
        cwd=tmp_path,
    )
    ours = twotail.reversal([1.5], hydro="nonlocal")
    assert_same_columns(ours, read_csv(tmp_path / "r.csv"))
    rft = twotail.reversal([1.5])
    # Every body's flow on every other lowers the reversal (docs/model.md).
    assert ours["reversal_hz"][0] < 0.95 * rft["reversal_hz"][0]
    with pytest.raises(ValueError, match="hydro"):
        twotail.reversal([1.5], hydro="bem")


def test_robots():
    default = twotail.default_robot()
    assert default["tails"]["short_length_um"] == 215.0
    assert twotail.robot_names() == ["figure2a", "figure4", "figure5"]
    fig2a = twotail.named_robot("figure2a")
    fig2a.pop("provenance", None), default.pop("provenance", None)
    assert fig2a == default
    assert twotail.named_robot("figure5")["head"] != default["head"]


def test_load_robot_reads_a_file(tmp_path):
    robot = twotail.default_robot()
    robot["tails"]["radius_um"] = 2.5
    path = tmp_path / "r.json"
    path.write_text(json.dumps(robot))
    assert twotail.load_robot(path)["tails"]["radius_um"] == 2.5
    assert twotail.load_robot(str(path)) == twotail.load_robot(path)


def test_bad_input_raises_value_error_with_the_library_message():
    with pytest.raises(ValueError, match=r"ratio = 200 is out of range: expected every value in \[1, 100\]"):
        twotail.sweep([200.0], [1.0])
    bad = twotail.default_robot()
    bad["tails"]["radius_mm"] = 1.0
    with pytest.raises(ValueError, match="radius_mm"):
        twotail.sweep([1.5], [1.0], robot=bad)
    bad = twotail.default_robot()
    bad["tails"]["radius_um"] = -2.0
    with pytest.raises(ValueError, match=r"tails.radius_um = -2 is out of range"):
        twotail.reversal([1.5], robot=bad)
    with pytest.raises(ValueError, match="strictly increasing"):
        twotail.sweep([2.0, 1.5], [1.0])
    with pytest.raises(ValueError, match="not a model"):
        twotail.sweep([1.5], [1.0], model="quadratic")
    with pytest.raises(ValueError, match="segments"):
        twotail.sweep([1.5], [1.0], segments=8)  # the steady model has none
    with pytest.raises(ValueError, match="threads = 0"):
        twotail.sweep([1.5], [1.0], threads=0)
    with pytest.raises(ValueError, match="shipped robots are figure2a, figure4, figure5"):
        twotail.named_robot("figure9")
    with pytest.raises(ValueError):
        twotail.sweep([1.5], [float("nan")])
    nan_robot = twotail.default_robot()
    nan_robot["fluid"]["viscosity_pa_s"] = float("nan")
    with pytest.raises(ValueError):
        twotail.sweep([1.5], [1.0], robot=nan_robot)
    with pytest.raises(TypeError):
        twotail.sweep([1.5], [1.0], robot=3)


def test_a_missing_file_raises_os_error(tmp_path):
    # A robot that is neither a file nor a shipped name is bad input, named
    # as the argument (the CLI's exit status 2), not a file error.
    with pytest.raises(ValueError, match="robot: .*name of a shipped robot"):
        twotail.sweep([1.5], [1.0], robot=str(tmp_path / "absent.json"))
    with pytest.raises(OSError):
        twotail.load_robot(tmp_path / "absent.json")
    with pytest.raises(OSError):
        twotail.fit(reversals=tmp_path / "absent.csv")


def test_simulate_equals_the_cli(cli, tmp_path):
    cli(
        "simulate", "--freq", "5", "--segments", "8", "--out", "t.csv",
        "--summary", "s.json", cwd=tmp_path,
    )
    ours = twotail.simulate(freq=5.0, segments=8)
    summary = json.loads((tmp_path / "s.json").read_text())
    for key, value in summary.items():
        assert ours[key] == value, key
    trajectory = read_csv(tmp_path / "t.csv")
    for name, values in trajectory.items():
        assert ours[name].tolist() == values, name
    # The lab frame: the head starts on the y axis's normal through the
    # origin, displaced by its beat, the body's +x along +y; the robot
    # swims along y (back, toward -y, at 5 Hz, above its reversal).
    assert abs(ours["y_um"][0]) < 1e-9
    assert abs(ours["x_um"][0]) < 10.0
    assert ours["head_angle_rad"][0] == pytest.approx(math.pi / 2, abs=0.2)
    assert ours["mean_velocity_um_s"] < 0
    assert ours["y_um"][-1] < 0


def test_simulate_a_schedule(cli, tmp_path):
    rows = [(0.5, 2.0, 0.0), (0.5, 10.0, 0.0)]
    (tmp_path / "plan.csv").write_text(
        "duration_s,frequency_hz,omega_z_rad\n" + "".join(f"{a},{b},{c}\n" for a, b, c in rows)
    )
    cli("simulate", "--schedule", "plan.csv", "--segments", "6", "--summary", "s.json", cwd=tmp_path)
    ours = twotail.simulate(schedule=rows, segments=6)
    assert ours["segments"] == json.loads((tmp_path / "s.json").read_text())["segments"]
    from_file = twotail.simulate(schedule=tmp_path / "plan.csv", segments=6)
    np.testing.assert_array_equal(from_file["y_um"], ours["y_um"])
    with pytest.raises(ValueError, match="either a frequency or a schedule"):
        twotail.simulate()


def test_field_equals_the_cli(cli, tmp_path):
    points = np.array([[0.0, 0.0, 0.0], [1.0, -2.0, 0.5], [3.0, 4.0, -1.0]])
    (tmp_path / "p.csv").write_text(
        "x_mm,y_mm,z_mm\n" + "".join(",".join(repr(float(v)) for v in p) + "\n" for p in points)
    )
    cli("field", "--points", "p.csv", "--out", "b.csv", "--time-s", "0.1", "--freq", "2", cwd=tmp_path)
    theirs = read_csv(tmp_path / "b.csv")
    b, grad = twotail.field(points, time_s=0.1, freq=2.0)
    assert b.shape == (3, 3) and grad.shape == (3, 3, 3)
    for k, axis in enumerate("xyz"):
        assert b[:, k].tolist() == theirs[f"b{axis}_mt"]
    flat = [name for name in theirs if name.startswith("db")]
    assert len(flat) == 9
    for n, name in enumerate(flat):
        assert grad[:, n // 3, n % 3].tolist() == theirs[name], name
    b_list, _ = twotail.field(points.tolist(), time_s=0.1, freq=2.0)
    np.testing.assert_array_equal(b, b_list)
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        twotail.field([[1.0, 2.0]])


def without_produced_by(doc):
    doc = dict(doc)
    doc.pop("produced_by", None)
    return doc


def test_fit_equals_the_cli(cli, tmp_path):
    cli("fit", "--no-loo", "--geometry", "fixed-short,fixed-long", "--no-plot", "--out", "fit.json", cwd=tmp_path)
    theirs = json.loads((tmp_path / "fit.json").read_text())
    ours = twotail.fit(geometry=["fixed-short", "fixed-long"], leave_one_out=False)
    robot = ours.pop("fitted_robot")
    assert without_produced_by(ours) == without_produced_by(theirs)
    assert robot["tails"]["radius_um"] == ours["fitted"]["radius_um"]["value"]


def test_uncertainty_equals_the_cli(cli, tmp_path):
    args = ["--vary", "radius_um=2.2:0.1", "--samples", "40", "--seed", "7", "--speed-at", "2,5"]
    cli("uncertainty", *args, "--out", "u", cwd=tmp_path)
    theirs = json.loads((tmp_path / "u" / "summary.json").read_text())
    ours = twotail.uncertainty(vary=["radius_um=2.2:0.1"], samples=40, seed=7, speed_at=[2.0, 5.0])
    samples = ours.pop("samples")
    assert ours["runs"] == theirs["runs"]
    assert_same_columns(samples, read_csv(tmp_path / "u" / "samples.csv"))


def test_design_reversal_equals_the_cli(cli, tmp_path):
    cli("design", "reversal", "--target-hz", "5", "--out", "d", cwd=tmp_path)
    theirs = json.loads((tmp_path / "d" / "design_reversal.json").read_text())
    ours = twotail.design_reversal(5.0)
    table = ours.pop("design_reversal")
    assert without_produced_by(ours) == without_produced_by(theirs)
    assert_same_columns(table, read_csv(tmp_path / "d" / "design_reversal.csv"))
    assert len(table["ratio"]) >= 1


def test_run_takes_a_manifest_job(cli, tmp_path):
    cli("sweep", "--ratio", "1.5,2", "--freq", "1:20:5", "--no-plot", "--keep-parts", "--out", "k.csv", cwd=tmp_path)
    manifest = next(tmp_path.glob("k*.parts")) / "manifest.json"
    job = json.loads(manifest.read_text())["job"]
    out = twotail.run(job)
    assert out["job"] == "sweep"
    assert out["manifest"]["job"] == job
    assert_same_columns(out["columns"], read_csv(tmp_path / "k.csv"))
    job["ratios"] = [2.0, 1.5]
    with pytest.raises(ValueError):
        twotail.run(job)
    with pytest.raises(ValueError, match="job"):
        twotail.run({"job": "dance"})


def test_ctrl_c_interrupts_a_long_call():
    script = textwrap.dedent(
        """
        import signal, sys, time, twotail
        # Python's own handler, even where the test runs with SIGINT
        # ignored (a background job of a shell inherits that).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        print("started", flush=True)
        t = time.time()
        try:
            # About 20 s of time-domain work (2,000 points).
            twotail.sweep([1.5], "1:20:2000", model="nonlinear", segments=16)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        sys.exit(1)
        """
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, text=True
    )
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=30)
    assert child.returncode == 0, out
    assert "interrupted" in out
    assert time.monotonic() - sent < 10.0


def test_ctrl_c_stops_only_the_call_it_interrupts():
    # Ctrl-C reaches the main thread: its call stops, and a call running at
    # that moment in a second thread (on its own pool, with its own
    # cancellation) finishes with the result it has alone.
    script = textwrap.dedent(
        """
        import os, signal, sys, threading, time
        import numpy as np
        import twotail

        def other_call():
            # About 1 s on one core, whatever the number of cores.
            return twotail.simulate(freq=5.0, segments=32, periods=400)

        caught = []
        def on_sigint(signum, frame):
            caught.append(time.monotonic())
            raise KeyboardInterrupt

        signal.signal(signal.SIGINT, on_sigint)
        other, span, calling = {}, [], threading.Event()
        def second_thread():
            span.append(time.monotonic())
            calling.set()
            try:
                other["result"] = other_call()
            except BaseException as e:
                other["error"] = repr(e)
            span.append(time.monotonic())

        thread = threading.Thread(target=second_thread)
        thread.start()
        calling.wait()
        kill = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
        kill.start()
        try:
            # About 2 s of steady points on one worker, in chunks of 4,096:
            # it stops at a chunk's end, milliseconds after the Ctrl-C, while
            # the second call checks for a stop at every step.
            twotail.sweep("1:2:250", "1:20:2000", threads=1)
            sys.exit("the main thread's call was not interrupted")
        except KeyboardInterrupt:
            pass
        thread.join()
        assert "error" not in other, other["error"]
        assert span[0] < caught[0] < span[1], "the second call was not running"
        alone = other_call()
        assert list(other["result"]) == list(alone)
        for key, value in alone.items():
            assert np.array_equal(other["result"][key], value), key
        print("ok", flush=True)
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.strip() == "ok"


def test_run_takes_monte_carlo_and_steering_jobs(cli, tmp_path):
    cli("uncertainty", "--vary", "radius_um=2.2:0.1", "--samples", "20", "--keep-parts", "--out", "u", cwd=tmp_path)
    job = json.loads((next(tmp_path.glob("u*.parts")) / "manifest.json").read_text())["job"]
    out = twotail.run(job)
    assert out["job"] == "monte-carlo"
    theirs = json.loads((tmp_path / "u" / "summary.json").read_text())
    assert out["runs"] == theirs["runs"]
    assert_same_columns(out["samples"], read_csv(tmp_path / "u" / "samples.csv"))

    steer = ["--ratio", "1.2:2:4", "--short-um", "150:250:3"]
    cli("design", "steer", *steer, "--keep-parts", "--out", "d", cwd=tmp_path)
    job = json.loads((next(tmp_path.glob("d*.parts")) / "manifest.json").read_text())["job"]
    out = twotail.run(job)
    assert out["job"] == "steer"
    theirs = json.loads((tmp_path / "d" / "design_steering.json").read_text())
    assert out["pairs"] == theirs["pairs"]


def test_a_jupyter_interrupt_stops_a_long_call():
    # The kernel's interrupt is a SIGINT too; the test extras install both.
    manager = pytest.importorskip("jupyter_client.manager")
    pytest.importorskip("ipykernel")
    km, kc = manager.start_new_kernel(kernel_name="python3")
    try:
        imported = kc.execute_interactive("import twotail", timeout=60)
        assert imported["content"]["status"] == "ok"
        msg_id = kc.execute('twotail.sweep([1.5], "1:20:2000", model="nonlinear", segments=16)')
        time.sleep(2.0)
        sent = time.monotonic()
        km.interrupt_kernel()
        while True:
            reply = kc.get_shell_msg(timeout=30)
            if reply["parent_header"].get("msg_id") == msg_id:
                break
        assert reply["content"]["status"] == "error"
        assert reply["content"]["ename"] == "KeyboardInterrupt"
        assert time.monotonic() - sent < 10.0
        # The kernel lives on and computes again.
        again = kc.execute_interactive(
            "assert len(twotail.sweep([1.5], [2.0])['ratio']) == 1", timeout=60
        )
        assert again["content"]["status"] == "ok"
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


def test_hostile_inputs_get_clear_errors_or_work(cli, tmp_path):
    # numpy values inside dicts are their values.
    robot = twotail.default_robot()
    robot["tails"]["radius_um"] = np.float32(2.2)
    robot["drive"]["band_hz"] = np.array([1.0, 20.0])
    assert len(twotail.sweep([1.5], [2.0], robot=robot)["ratio"]) == 1
    robot["tails"]["radius_um"] = float("nan")
    with pytest.raises(ValueError, match="finite numbers only"):
        twotail.sweep([1.5], [2.0], robot=robot)
    # Schedules and bounds as lists or arrays.
    rows = np.array([[0.2, 5.0, 0.0]])
    a = twotail.simulate(schedule=rows, segments=4)
    b = twotail.simulate(schedule=rows.tolist(), segments=4)
    np.testing.assert_array_equal(a["y_um"], b["y_um"])
    fitted = twotail.fit(bounds={"radius_um": [1.0, 3.0]}, leave_one_out=False)
    assert fitted["fitted"]["radius_um"]["bounds"] == [1.0, 3.0]
    assert "the default robot" in fitted["fitted_robot"]["provenance"]
    # A Monte Carlo with no groups is refused, not a panic.
    job = {"job": "monte-carlo"}
    cli("uncertainty", "--vary", "radius_um=2.2:0.1", "--samples", "5", "--groups", "paper",
        "--keep-parts", "--out", "u", cwd=tmp_path)
    job = json.loads((next(tmp_path.glob("u*.parts")) / "manifest.json").read_text())["job"]
    job["groups"] = []
    with pytest.raises(ValueError, match="groups"):
        twotail.run(job)
    # Grids too large to hold in memory are refused before any work.
    with pytest.raises(ValueError, match="at most 5000000 in memory"):
        twotail.sweep("1:2:3000", "1:20:3000")
    # The robot's label is recorded as the CLI records it.
    assert twotail.design_reversal(5.0, robot="figure4")["produced_by"]["config"] == "figure4 (shipped)"
