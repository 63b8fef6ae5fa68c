"""The Python module against the command line (ctest -L python; python/CMakeLists.txt sets
PYTHONPATH, SHAKEDEM_CLI (the program) and SHAKEDEM_SOURCE_DIR)."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import shakedem

CLI = os.environ.get("SHAKEDEM_CLI", "shakedem")
SOURCE = Path(os.environ.get("SHAKEDEM_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def cli(*args, cwd=None):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def without_wall_time(d):
    return {k: v for k, v in d.items() if k != "wall_time_s"}


def test_abrupt_onset_of_twenty_balls_equals_the_command_line_to_the_last_digit():
    py = shakedem.onset(count=20, amplitude_m=1e-3, protocol="paper")
    line = cli("onset", "--balls", 20, "--amplitude", "1e-3", "--protocol", "paper", "--json")
    assert line.returncode == 0, line.stderr
    cmd = json.loads(line.stdout)
    assert without_wall_time(py) == without_wall_time(cmd)
    assert py["detached"] and py["balls"] == 20
    # The same point from the default scenario dict with its section edited.
    sc = shakedem.scenario("column")
    sc["grains"]["count"] = 20
    sc["plate"]["amplitude_m"] = 1e-3
    sc["onset"]["protocol"] = "paper"
    assert without_wall_time(shakedem.onset(sc)) == without_wall_time(cmd)


def test_calls_from_several_threads_wait_for_each_other():
    import threading
    results = []
    threads = [threading.Thread(target=lambda: results.append(
        without_wall_time(shakedem.onset(count=2, amplitude_m=1e-3, protocol="paper")))) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert len(results) == 3 and results[0] == results[1] == results[2]


def test_an_unknown_key_raises_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[grains]\ncolour = 3\n")
    line = cli("onset", bad)
    assert line.returncode == 2
    with pytest.raises(shakedem.ParameterError) as e:
        shakedem.onset({"grains": {"colour": 3}})
    assert line.stderr.strip() == f"shakedem: {e.value}"
    # A value out of range, and an override that is no key.
    line = cli("onset", "--balls", "-3")
    with pytest.raises(shakedem.ParameterError, match=r"grains.count = -3: must be an integer"):
        shakedem.onset(count=-3)
    with pytest.raises(shakedem.ParameterError, match="did you mean amplitude_m"):
        shakedem.onset(amplitud=1e-3)
    with pytest.raises(shakedem.ParameterError, match="frequency_hz: required"):
        shakedem.run(duration_s=0.01)
    with pytest.raises(shakedem.ParameterError, match="frequency_hz = -20 Hz"):
        shakedem.Simulation("bed", frequency_hz=-20)


def test_numpy_views_see_the_state_change_after_step():
    sim = shakedem.Simulation(frequency_hz=15.0, count=3, amplitude_m=2e-3, protocol="paper")
    assert (sim.dimension, sim.size) == (2, 3)
    pos, vel = sim.positions_m, sim.velocities_m_s
    assert pos.shape == (3, 2) and not pos.flags.writeable
    before = pos.copy()
    heights = pos[:, 1]  # a view of a view
    seen = []
    taken = sim.step(20000, observer=lambda s: seen.append(s.time_s), every=5000)
    assert taken == 20000 and sim.steps == 20000
    assert seen == pytest.approx([0.005, 0.01, 0.015, 0.02], rel=1e-12)
    assert not np.array_equal(before, pos)  # no copy: the same memory, moved on
    assert np.shares_memory(pos, sim.positions_m)
    assert np.array_equal(heights, sim.positions_m[:, 1])
    assert np.any(vel != 0.0) and sim.forces_n.shape == (3, 2)
    assert sim.radii_m.tolist() == [0.0125] * 3
    with pytest.raises(shakedem.ParameterError, match="every"):
        sim.step(10, observer=lambda s: None, every=0)


def test_a_column_run_gives_the_command_lines_tables(tmp_path):
    args = dict(frequency_hz=15.0, duration_s=0.02, count=4, amplitude_m=2e-3, protocol="paper")
    r = shakedem.run(out=tmp_path / "py", **args)
    line = cli("run", "--balls", 4, "--amplitude", "2e-3", "--protocol", "paper", "--frequency", 15,
               "--duration", 0.02, "--no-figures", "--out", tmp_path / "cmd")
    assert line.returncode == 0, line.stderr
    assert (tmp_path / "py" / "series.csv").read_bytes() == (tmp_path / "cmd" / "series.csv").read_bytes()
    series = r["series"]
    assert series["time_s"][0] == 0.0 and series["time_s"][-1] == pytest.approx(0.02)
    assert len(series["time_s"]) == r["summary"]["rows"]
    assert r["summary"]["balls"] == 4 and r["folder"] == str(tmp_path / "py")
    # Without out=: the tables, and no folder left.
    r2 = shakedem.run(**args)
    assert r2["folder"] is None and np.array_equal(r2["series"]["y3_m"], series["y3_m"])


def test_an_empty_out_is_refused_not_taken_for_this_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bed").mkdir()
    (tmp_path / "bed" / "a.txt").write_text("mine\n")
    with pytest.raises(ValueError, match="an empty folder name"):
        shakedem.run(out="", frequency_hz=15.0, duration_s=0.01, count=2)
    assert (tmp_path / "bed" / "a.txt").read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bed"]


def test_sweep_and_collision(tmp_path):
    s = shakedem.sweep(balls=[2], amplitudes_m=[1e-3], protocols=["paper"], jobs=1, out=tmp_path / "s")
    one = shakedem.onset(count=2, amplitude_m=1e-3, protocol="paper")
    assert s["onset"]["critical_frequency_hz"].tolist() == [one["critical_frequency_hz"]]
    c = shakedem.run("collision", speeds_m_s=[0.1, 1.0])
    e = c["collision"]["restitution"]
    assert e.shape == (2,) and np.all((0 < e) & (e < 1)) and e[1] < e[0]  # viscoelastic: less elastic faster
    np.testing.assert_allclose(e, c["collision"]["restitution_theory"], rtol=2e-3)


def test_states_equals_the_command_line(tmp_path):
    opts = ["--ramp-periods", "2", "--transient-periods", "4", "--observe-periods", "8"]
    line = cli("states", "--balls", 2, "--gamma", "1.5,3", "--frequency", 40, *opts, "--no-figures",
               "--out", tmp_path / "cmd")
    assert line.returncode == 0, line.stderr
    r = shakedem.states(count=2, gamma=[1.5, 3.0], frequency_hz=40, ramp_periods=2, transient_periods=4,
                        observe_periods=8)
    cmd = shakedem.read_table(tmp_path / "cmd" / "states.csv")
    assert set(r["states"]) == set(cmd)
    for name in cmd:
        if name != "wall_time_s":
            np.testing.assert_array_equal(r["states"][name], cmd[name], err_msg=name)
    assert r["states"]["inelastic_ball_period"].tolist() == [1, 1]
    assert len(r["takeoff"]["gamma"]) > 0
    # The second and third axes: the held frequency and the grains, as lists.
    grid = shakedem.states(gamma=[1.5], frequency_hz=[40, 41], balls=[1, 2], ramp_periods=2, transient_periods=4,
                           observe_periods=8)["states"]
    assert grid["grains"].tolist() == [1, 1, 2, 2]
    assert grid["frequency_hz"].tolist() == [40.0, 41.0, 40.0, 41.0]


SLOW_CALLS = {
    "run": "shakedem.run(frequency_hz=15.0, duration_s=1e4, count=20)",
    "step": "shakedem.Simulation(frequency_hz=15.0, count=20).step(10**10)",
}


@pytest.mark.parametrize("what", sorted(SLOW_CALLS))
def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(what):
    script = textwrap.dedent(f"""
        import sys, shakedem
        print("ready", flush=True)
        try:
            {SLOW_CALLS[what]}
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True)
            sys.exit(7)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 7, err
    assert "KeyboardInterrupt" in out
    assert time.monotonic() - t0 < 30


def test_scenarios_as_dicts():
    bed = shakedem.scenario("bed")
    assert bed["experiment"]["kind"] == "bed" and "bed" in bed
    # "kind" is a key of [experiment] and of [integrator]: a section must say which.
    with pytest.raises(shakedem.ParameterError, match="kind: a key of the sections experiment, integrator"):
        shakedem.run("bed", kind="velocity_verlet")
    with pytest.raises(shakedem.ParameterError, match="neither a file nor an experiment"):
        shakedem.onset("nowhere.toml")
    with pytest.raises(shakedem.ParameterError, match="a collision, which has no onset"):
        shakedem.onset("collision")


def test_the_example_notebook_draws_fig9(tmp_path):
    """examples/fig9.ipynb executed (nbconvert, the kernel of this interpreter): no error, one figure."""
    run = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                          str(SOURCE / "examples" / "fig9.ipynb"), "--output-dir", str(tmp_path),
                          "--output", "fig9.ipynb", "--ExecutePreprocessor.timeout=600"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    nb = json.loads((tmp_path / "fig9.ipynb").read_text())
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert not [o for o in outputs if o["output_type"] == "error"]
    assert sum("image/png" in o.get("data", {}) for o in outputs) == 1


# Issue 35: the command line's names, numpy values, __all__, Simulation's properties, load(), as_frame.

def test_the_command_lines_names_and_numpy_values_give_the_same_onset_to_the_last_digit():
    keys = shakedem.onset(count=2, amplitude_m=1e-3, protocol="paper")
    cli_names = shakedem.onset(balls=np.int64(2), amplitude=np.float32(1e-3), protocol="paper")
    assert without_wall_time(cli_names) == without_wall_time(keys)
    zero_d = shakedem.onset(balls=np.array(2), amplitude_m=np.array(1e-3), protocol=np.str_("paper"))
    assert without_wall_time(zero_d) == without_wall_time(keys)
    # The same names in a scenario dict, and the table of aliases.
    sc = shakedem.scenario("column")
    sc["grains"]["count"] = np.int32(2)
    sc["plate"]["amplitude_m"] = np.float64(1e-3)
    assert without_wall_time(shakedem.onset(sc, protocol="paper")) == without_wall_time(keys)
    assert shakedem.ALIASES["balls"] == "count" and shakedem.ALIASES["frequency"] == "frequency_hz"


def test_an_alias_and_its_key_together_are_refused_naming_both():
    with pytest.raises(shakedem.ParameterError, match=r"count and balls: the same setting \(count\) given twice"):
        shakedem.onset(count=2, balls=3)
    with pytest.raises(shakedem.ParameterError, match=r"frequency_hz and frequency"):
        shakedem.run(frequency_hz=15, frequency=16, duration_s=0.01, count=2)
    with pytest.raises(shakedem.ParameterError, match=r"amplitudes_m and amplitudes"):
        shakedem.sweep(amplitudes_m=[1e-3], amplitudes=[2e-3])


def test_every_function_takes_the_same_names(tmp_path):
    # run: frequency= and duration= as on the command line, numpy values; the bytes of --balls ...
    line = cli("run", "--balls", 3, "--amplitude", "2e-3", "--protocol", "paper", "--frequency", 15,
               "--duration", 0.01, "--no-figures", "--out", tmp_path / "cmd")
    assert line.returncode == 0, line.stderr
    shakedem.run(balls=np.int64(3), amplitude=np.float32(2e-3), protocol="paper", frequency=np.float32(15),
                 duration=np.float64(0.01), out=tmp_path / "py")
    assert (tmp_path / "py" / "series.csv").read_bytes() == (tmp_path / "cmd" / "series.csv").read_bytes()
    # sweep: balls= and count= alike, 1-d arrays for lists.
    a = shakedem.sweep(balls=np.array([2]), amplitudes=np.array([1e-3], dtype=np.float32),
                       protocols=np.array(["paper"]), jobs=np.int64(1))
    b = shakedem.sweep(count=[2], amplitudes_m=[1e-3], protocols=["paper"], jobs=1)
    assert a["onset"]["critical_frequency_hz"].tolist() == b["onset"]["critical_frequency_hz"].tolist()
    # Simulation: frequency= and balls=.
    sim = shakedem.Simulation(frequency=np.float32(15), balls=np.int64(3), amplitude=2e-3, protocol="paper")
    assert sim.size == 3 and sim.frequency_hz == 15.0 and sim.amplitude_m == 2e-3


def test_the_namespace_lists_its_public_names():
    assert "np" not in shakedem.__all__ and "os" not in shakedem.__all__ and "json" not in shakedem.__all__
    assert "tomli_w" not in shakedem.__all__
    for name in ("onset", "run", "resume", "sweep", "states", "scenario", "load", "Simulation", "ALIASES"):
        assert name in shakedem.__all__ and hasattr(shakedem, name)
    assert not {"np", "os", "json", "tomli_w"} & set(dir(shakedem))
    namespace = {}
    exec("from shakedem import *", namespace)
    assert "np" not in namespace and "load" in namespace


def test_simulation_shows_its_state_and_parameters_as_read_only_properties():
    names = set(dir(shakedem.Simulation))
    for name in ("step", "time_s", "dt_s", "steps", "step_count", "size", "dimension", "frequency_hz",
                 "amplitude_m", "experiment", "positions_m", "velocities_m_s", "forces_n", "radii_m",
                 "angular_velocities_rad_s", "kinetic_energy_j"):
        assert name in names, name
    sim = shakedem.Simulation(frequency_hz=15.0, count=2, amplitude_m=1e-3, protocol="paper")
    assert (sim.experiment, sim.dimension, sim.size, len(sim)) == ("column", 2, 2, 2)
    assert sim.dt_s == 1e-6 and sim.time_s == 0.0 and sim.step_count == 0
    sim.step(100)
    assert sim.step_count == sim.steps == 100 and sim.time_s == pytest.approx(1e-4, rel=1e-12)
    assert sim.kinetic_energy_j >= 0.0
    with pytest.raises(AttributeError):
        sim.time_s = 1.0
    with pytest.raises(AttributeError):
        sim.nothing


def test_load_reads_a_run_folder_as_run_returns_it(tmp_path):
    r = shakedem.run(frequency_hz=15.0, duration_s=0.01, count=2, out=tmp_path / "run")
    back = shakedem.load(tmp_path / "run")
    assert back["kind"] is not None and back["summary"] == r["summary"]
    assert set(back) == set(r) | {"kind"}
    for name, value in r.items():
        if isinstance(value, dict) and name != "summary":
            assert set(back[name]) == set(value)
            for column in value:
                np.testing.assert_array_equal(back[name][column], value[column])
    line = [ln for ln in (tmp_path / "run" / ".shakedem-files").read_text().splitlines() if ln.startswith("kind ")]
    assert back["kind"] == line[0].split(" ", 1)[1]
    (tmp_path / "mine").mkdir()
    assert shakedem.load(tmp_path / "mine") == {"folder": str(tmp_path / "mine"), "kind": None}
    with pytest.raises(FileNotFoundError, match="not a folder"):
        shakedem.load(tmp_path / "nowhere")


def test_as_frame_gives_pandas_data_frames(tmp_path):
    pd = pytest.importorskip("pandas")
    r = shakedem.run(frequency_hz=15.0, duration_s=0.01, count=2, out=tmp_path / "run", as_frame=True)
    assert isinstance(r["series"], pd.DataFrame) and isinstance(r["summary"], dict)
    table = shakedem.read_table(tmp_path / "run" / "series.csv")
    np.testing.assert_array_equal(r["series"]["time_s"].to_numpy(), table["time_s"])
    back = shakedem.load(tmp_path / "run", as_frame=True)
    assert isinstance(back["series"], pd.DataFrame) and list(back["series"].columns) == list(table)
    s = shakedem.sweep(balls=[2], amplitudes_m=[1e-3], protocols=["paper"], jobs=1, as_frame=True)
    assert isinstance(s["onset"], pd.DataFrame) and len(s["onset"]) == 1


def test_as_frame_without_pandas_names_the_package(tmp_path, monkeypatch):
    import builtins
    real = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("No module named 'pandas'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(ImportError, match="python3-pandas"):
        shakedem.run(frequency_hz=15.0, duration_s=0.01, count=2, as_frame=True)
    (tmp_path / "t.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ImportError, match="python3-pandas"):
        shakedem.read_table(tmp_path / "t.csv", as_frame=True)
    assert shakedem.read_table(tmp_path / "t.csv")["a"].tolist() == [1]
