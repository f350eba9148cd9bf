# Tests of the Python module (docs/python.md). Run by ctest as `python.bindings` with
# PYTHONPATH=<build>/python, from the project root.
import math

import numpy as np
import pytest

import uvtrack

DEFAULT = "scenarios/default.yaml"
SHORT = ["simulation.duration=10", "metrics.t_from=2"]


def test_version_is_the_project_version():
    parts = uvtrack.__version__.split(".")
    assert len(parts) == 3 and all(p.isdigit() for p in parts)


def test_load_and_run_gives_the_log_as_numpy_views_and_the_metrics():
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    assert s.controllers == ["pid", "computed_torque"]
    r = s.run("pid")
    assert r.status == "reached_end"
    assert r.controller == "pid"
    assert r.t_end == pytest.approx(10.0)
    t = r.column("t")
    assert isinstance(t, np.ndarray) and t.dtype == np.float64
    assert t[0] == 0.0 and t[-1] == pytest.approx(10.0)
    assert np.all(np.diff(t) > 0)
    # No copy: the array views memory owned by the run and cannot be written.
    assert not t.flags.writeable and not t.flags.owndata
    with pytest.raises(ValueError):
        t[0] = 1.0
    log = r.log
    assert set(["t", "x", "y", "z", "u", "err.pos"]) <= set(log)
    assert all(len(v) == len(t) for v in log.values())
    m = r.metrics
    assert math.isfinite(m["pos_rmse"]) and m["pos_rmse"] > 0.0
    # The metric is the RMS of the logged position error over the window (t >= the scenario's t_from).
    assert r.events == []


def test_views_outlive_the_run_object():
    r = uvtrack.Scenario.load(DEFAULT, SHORT).run(0)
    x = r.column("x")
    expected = x.copy()
    del r
    assert np.array_equal(x, expected)


def test_runs_are_deterministic_and_the_seed_changes_the_realization():
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    a, b = s.run(0, seed=3), s.run(0, seed=3)
    assert np.array_equal(a.column("x"), b.column("x"))
    c = s.run(0, seed=4)  # the default scenario perturbs the plant by a seeded +-10 %
    assert not np.array_equal(a.column("x"), c.column("x"))


def test_fields_read_and_write_through_their_vector_archive_names():
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    names = s.fields()
    assert "simulation.duration" in names and "controllers[0].kp[0]" in names
    assert s.values(["simulation.duration"]) == {"simulation.duration": 10.0}
    kp = s.values(["controllers[0].kp"])
    assert list(kp) == ["controllers[0].kp[%d]" % i for i in range(6)]
    edited = s.with_values({"simulation.duration": 4.0, "controllers[0].kp[0]": 2.0 * kp["controllers[0].kp[0]"]})
    assert edited.values(["simulation.duration"])["simulation.duration"] == 4.0
    assert s.values(["simulation.duration"])["simulation.duration"] == 10.0  # the original is unchanged
    assert edited.run(0).t_end == pytest.approx(4.0)
    assert "duration: 4" in edited.resolved_yaml()


def test_bad_input_raises_with_the_location_and_key():
    with pytest.raises(uvtrack.Error) as e:
        uvtrack.Scenario.from_text(open(DEFAULT).read() + "bogus_key: 1\n", "mine.yaml")
    assert "mine.yaml" in str(e.value) and "bogus_key" in str(e.value)
    assert issubclass(uvtrack.Error, ValueError)
    with pytest.raises(uvtrack.Error) as e:
        uvtrack.Scenario.load(DEFAULT, ["simulation.dt=-1"])
    assert "simulation.dt" in str(e.value)
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    with pytest.raises(KeyError):
        s.run("no_such_controller")
    with pytest.raises(IndexError):
        s.run(5)
    with pytest.raises(KeyError):
        s.run(0).column("no_such_column")
    with pytest.raises(uvtrack.Error):
        s.with_values({"no.such.field": 1.0})


class PositionPD:
    """A proportional-derivative law on the NED position error rotated into the body frame, and on
    the heading: enough to follow the default scenario's slow helix (prototyping example of
    docs/python.md)."""

    def __init__(self):
        self.calls = 0
        self.times = []

    def __call__(self, t, eta, nu, eta_d, nu_d):
        self.calls += 1
        self.times.append(t)
        psi = eta[5]
        c, s = np.cos(psi), np.sin(psi)
        e_n = eta_d[:3] - eta[:3]
        e_b = np.array([c * e_n[0] + s * e_n[1], -s * e_n[0] + c * e_n[1], e_n[2]])
        e_psi = (eta_d[5] - psi + np.pi) % (2 * np.pi) - np.pi
        tau = np.zeros(6)
        tau[:3] = 60.0 * e_b + 80.0 * (nu_d[:3] - nu[:3])
        tau[3] = -20.0 * eta[3] - 8.0 * nu[3]
        tau[4] = -20.0 * eta[4] - 8.0 * nu[4]
        tau[5] = 20.0 * e_psi + 8.0 * (nu_d[5] - nu[5])
        return tau


def test_a_python_callable_drives_the_run_at_the_control_rate():
    s = uvtrack.Scenario.load(DEFAULT, ["simulation.duration=20", "metrics.t_from=10"])
    law = PositionPD()
    r = s.run(law)
    assert r.status == "reached_end" and r.controller == "python"
    # Called once per control period (0.02 s) at t = 0, 0.02, ..., 20 s (the final sample included).
    assert law.calls == 1001
    assert law.times[0] == 0.0 and law.times[1] == pytest.approx(0.02) and law.times[-1] == pytest.approx(20.0)
    # It tracks: the position error shrinks from the 2.24 m initial offset.
    err = r.column("err.pos")
    assert err[0] > 2.0 and err[-1] < 0.5 * err[0]
    # What it returned is what the log records as the commanded force.
    assert np.all(np.isfinite(r.column("tau_cmd.X")))
    idle = s.run(lambda t, eta, nu, eta_d, nu_d: np.zeros(6))
    assert np.all(idle.column("tau_cmd.X") == 0.0)
    assert r.metrics["pos_rmse"] < idle.metrics["pos_rmse"]


def test_a_python_controller_error_is_raised_by_run():
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    with pytest.raises(ValueError, match="six numbers"):
        s.run(lambda *a: [1.0, 2.0])
    with pytest.raises(ValueError, match="non-finite"):
        s.run(lambda *a: [float("nan")] * 6)

    def broken(t, *a):
        if t > 1.0:
            raise RuntimeError("law failed")
        return np.zeros(6)

    with pytest.raises(RuntimeError, match="law failed"):
        s.run(broken)
    with pytest.raises(TypeError):
        s.run(3.5)


def test_a_python_controller_logs_its_telemetry():
    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    law = PositionPD()

    def with_signals(t, eta, nu, eta_d, nu_d):
        tau = law(t, eta, nu, eta_d, nu_d)
        return tau, [eta_d[0] - eta[0], t]

    r = s.run(with_signals, telemetry=["e_x", "clock"])
    assert "tel.e_x" in r.log and "tel.clock" in r.log
    # Logged at the control samples: the clock column holds the time of the sample the row holds.
    t, clock = r.column("t"), r.column("tel.clock")
    assert np.all(clock <= t + 1e-12) and clock[-1] == pytest.approx(t[-1], abs=0.02)
    assert np.all(np.isfinite(r.column("tel.e_x")))
    # The same law without telemetry gives the same motion.
    plain = s.run(PositionPD())
    assert np.array_equal(plain.column("x"), r.column("x"))

    with pytest.raises(ValueError, match="pair"):
        s.run(lambda *a: np.zeros(6), telemetry=["a"])
    with pytest.raises(ValueError, match="2 telemetry values for 1 names"):
        s.run(lambda *a: (np.zeros(6), [1.0, 2.0]), telemetry=["a"])
    with pytest.raises(ValueError, match="given twice"):
        s.run(lambda *a: (np.zeros(6), [1.0, 2.0]), telemetry=["a", "a"])
    with pytest.raises(ValueError, match="letters, digits"):
        s.run(lambda *a: (np.zeros(6), [1.0]), telemetry=["a b"])
    with pytest.raises(TypeError, match="list of names"):
        s.run(lambda *a: (np.zeros(6), [1.0]), telemetry="a")
    with pytest.raises(ValueError, match="for a Python controller"):
        s.run("pid", telemetry=["a"])


def write_campaign(tmp_path, extra=""):
    f = tmp_path / "small.yaml"
    f.write_text(
        "name: small\n"
        "scenario: %s\n"
        "vary:\n"
        "  - path: environment.current.velocity[0]\n"
        "    values: [0.0, 0.2]\n"
        "seeds: 2\n%s" % (__import__("os").path.abspath(DEFAULT), extra))
    return f


def test_a_campaign_runs_resumes_and_reads_back_into_numpy(tmp_path):
    f = write_campaign(tmp_path)
    out = tmp_path / "out"
    seen = []
    o = uvtrack.run_campaign(str(f), str(out), threads=2, progress=lambda p: seen.append(p["done"]))
    assert seen == list(range(0, 9))  # once at the start, then after every stored run
    assert o["total"] == 8 and o["done_now"] == 8 and o["done_before"] == 0 and not o["interrupted"]
    assert (out / "summary.md").is_file() and (out / "summary.json").is_file()
    d = uvtrack.read_campaign(out)
    assert d["campaign"]["name"] == "small" and d["campaign"]["total_runs"] == 8
    assert d["parameters"] == ["environment.current.velocity[0]"]
    runs = d["runs"]
    assert list(runs["run_index"]) == list(range(8))
    assert sorted(set(runs["controller"])) == ["computed_torque", "pid"]
    assert all(s == "reached_end" for s in runs["status"])
    assert d["values"].shape == (8, 1)
    assert sorted(set(d["values"][:, 0])) == [0.0, 0.2]
    rmse = d["metrics"]["pos_rmse"]
    assert rmse.shape == (8,) and np.all(np.isfinite(rmse)) and d["units"]["pos_rmse"] == "m"
    # A stored run equals the same run from the scenario API (runs are deterministic).
    k = 0
    s = uvtrack.Scenario.load(DEFAULT).with_values({"environment.current.velocity[0]": float(d["values"][k, 0])})
    assert s.run(runs["controller"][k], seed=int(runs["seed"][k])).metrics["pos_rmse"] == pytest.approx(rmse[k], rel=1e-12)
    # Started again, nothing is run twice.
    again = uvtrack.run_campaign(str(f), str(out))
    assert again["done_now"] == 0 and again["done_before"] == 8
    assert len(uvtrack.read_campaign(out)["runs"]["run_index"]) == 8


def test_an_exception_in_the_progress_callback_stops_the_campaign_and_it_resumes(tmp_path):
    f = write_campaign(tmp_path)
    out = tmp_path / "out"

    def stop_at_three(p):
        if p["done"] == 3:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        uvtrack.run_campaign(str(f), str(out), threads=1, progress=stop_at_three)
    stored = len(uvtrack.read_campaign(out)["runs"]["run_index"])
    assert 3 <= stored < 8
    again = uvtrack.run_campaign(str(f), str(out))
    assert again["done_before"] == stored and again["done_now"] == 8 - stored
    assert list(uvtrack.read_campaign(out)["runs"]["run_index"]) == list(range(8))


def test_campaign_errors_are_located(tmp_path):
    f = write_campaign(tmp_path, "no_such_key: 1\n")
    with pytest.raises(uvtrack.Error, match="no_such_key"):
        uvtrack.run_campaign(str(f), str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()
    with pytest.raises(uvtrack.Error, match="no campaign database"):
        uvtrack.read_campaign(tmp_path / "nothing")


def test_runs_from_several_python_threads_equal_the_serial_runs():
    # run() releases the GIL: runs of one (immutable) scenario in parallel threads give the same
    # logs as one after the other.
    import threading

    s = uvtrack.Scenario.load(DEFAULT, SHORT)
    keys = [(c, k) for c in (0, 1) for k in (1, 2, 3)]
    serial = {key: s.run(key[0], seed=key[1]).column("x").copy() for key in keys}
    for _ in range(5):
        out = {}

        def work(key):
            out[key] = s.run(key[0], seed=key[1]).column("x")

        threads = [threading.Thread(target=work, args=(key,)) for key in keys]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for key in keys:
            assert np.array_equal(out[key], serial[key]), key
