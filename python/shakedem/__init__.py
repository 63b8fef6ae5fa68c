"""shakedem from Python: the commands as functions, scenarios as dicts.

    import shakedem
    r = shakedem.onset(count=20, amplitude_m=1e-3, protocol="paper")
    r = shakedem.onset(balls=20, amplitude=1e-3, protocol="paper")   # the same: the command line's names
    r["critical_frequency_hz"], r["gamma"]

The functions run the program's own commands in this process (shakedem._core,
python/src/core.cpp), so they check the same things, raise with the same
messages and give the same numbers as the command line, to the last digit:

- ``onset(scenario=None, **overrides) -> dict``: ``shakedem onset --json``.
- ``run(scenario=None, *, frequency_hz=None, out=None, ...) -> dict``: ``shakedem
  run``; the folder's tables (every CSV) as dicts of column name -> numpy array,
  run.json as "summary", and "folder" (None without ``out=``: a temporary one).
- ``resume(folder, duration_s=None) -> dict``: ``shakedem run --resume``.
- ``sweep(scenario=None, *, balls, amplitudes_m, protocols, out=None, jobs=None)
  -> dict``: ``shakedem sweep``; "onset" is onset.csv's table.
- ``states(scenario=None, *, gamma, frequency_hz=None | amplitude_m=None, out=None, jobs=None)
  -> dict``: ``shakedem states``; "states" is states.csv's table, "takeoff" takeoff.csv's.
- ``scenario(kind="column") -> dict``: the built-in default (``shakedem scenario``).
- ``load(folder) -> dict``: any result folder read as run() returns it, plus "kind"
  (its .shakedem-files' ``kind NAME``).
- ``Simulation(scenario=None, *, frequency_hz=None, **overrides)``: the engine,
  stepped from Python, its state as numpy arrays that follow it.

Calls run one at a time (the output capture and the Ctrl-C handler are the
process's): threads calling at once wait for each other.

A scenario is a dict with the TOML file's sections and keys (the units are in
the key names), a path to a TOML file, an experiment's name ("column", "bed",
"collision") or None (the paper's column). Overrides are scenario keys: a key
alone (``amplitude_m=1e-3``) where its name is found in one section only, or a
section as a dict (``contact={"friction": 0.3}``). Every function also takes the
command line's option names (ALIASES: ``balls`` for ``count``, ``amplitude`` for
``amplitude_m``, ``frequency`` for ``frequency_hz``, ...); giving both names of one
setting raises ParameterError. numpy scalars and arrays are taken wherever a number
or a list is (a float32 as the decimal it prints as). The functions that return
tables (run, resume, sweep, states, load, read_table) take as_frame=True for pandas
DataFrames (python3-pandas). Bad input raises
ParameterError with the command line's message; Ctrl-C raises
KeyboardInterrupt once the command has stopped (a folder keeps what finished,
as on the command line).
"""

from __future__ import annotations

import copy
import csv
import difflib
import functools
import json
import os
import tempfile
import tomllib
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import tomli_w

from . import _core

__all__ = [
    "ParameterError",
    "SimulationError",
    "ToolError",
    "Simulation",
    "onset",
    "run",
    "resume",
    "sweep",
    "states",
    "scenario",
    "read_table",
    "load",
    "ALIASES",
    "version",
    "echo_progress",
]


def __dir__():
    """The public names only (not the modules the package imports)."""
    return sorted(__all__)

ParameterError = _core.ParameterError
SimulationError = _core.SimulationError
ToolError = _core.ToolError
version = _core.version

#: Copy the commands' progress lines (their stderr) to this process's stderr as they come.
echo_progress = True

_EXPERIMENTS = ("column", "bed", "collision")

#: The command line's option names (without the dashes, '-' as '_') -> the name every function
#: takes: a scenario key (its section found by the scenario's kind, as for any key) or a
#: function's own argument. Either name is accepted by every function (onset, run, resume, sweep,
#: states, Simulation); giving both is an error naming both.
ALIASES: dict[str, str] = {
    # the grains and their material
    "balls": "count",                      # --balls: grains.count (sweep, states: the sizes N)
    "radius": "radius_m",                  # grains.radius_m, bed.radius_m or collision.radius_m
    "radius_max": "radius_max_m",          # bed.radius_max_m
    "young": "young_pa",
    "density": "density_kg_m3",
    "width": "width_m",                    # bed.width_m
    "settle_energy": "settle_energy_fraction",
    "settle_max_time": "settle_max_time_s",
    "compaction_amplitude": "compaction_amplitude_m",
    # contact and integrator
    "dissipation": "dissipation_s",
    "law_restitution": "restitution",
    "dt": "dt_s",
    # the drive and the onset search
    "amplitude": "amplitude_m",            # plate.amplitude_m
    "amplitudes": "amplitudes_m",          # sweep
    "frequency": "frequency_hz",           # run, states, Simulation; bed_run.frequency_hz
    "fmin": "fmin_hz",
    "fmax": "fmax_hz",
    "tolerance": "tolerance_hz",
    "chirp_rate": "chirp_rate_hz_s",
    "ramp_time": "ramp_time_s",
    "scan_step": "scan_step_hz",
    "duration": "duration_s",              # onset.duration_s or bed_run.duration_s; resume
    "output_interval": "interval_s",       # output.interval_s
    # collisions
    "speed": "speed_m_s",
    "speeds": "speeds_m_s",
    # run's outputs
    "snapshots": "snapshots_s",
    "vtk_interval": "vtk_interval_s",
    "checkpoint_interval": "checkpoint_interval_s",
}


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as Python numbers and lists, in dicts, lists and tuples too.

    A float32 (or float16) becomes the double its shortest decimal names (numpy.float32(1e-3) ->
    1e-3, not 0.0010000000474974513): the value as typed, not its binary neighbour."""
    if isinstance(value, np.ndarray):
        return _plain(value[()]) if value.ndim == 0 else [_plain(v) for v in value]
    if isinstance(value, np.generic):
        if isinstance(value, np.bool_):
            return bool(value)
        if isinstance(value, np.integer):
            return int(value)
        if isinstance(value, np.floating):
            return float(str(value)) if value.dtype.itemsize < 8 else float(value)
        return value.item()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _names(kwargs: Mapping[str, Any]) -> dict:
    """Keyword arguments with the command line's names as their keys' (ALIASES), numpy as Python."""
    out: dict[str, Any] = {}
    given: dict[str, str] = {}
    for name, value in kwargs.items():
        key = ALIASES.get(name, name)
        if key in given:
            raise ParameterError(f"{given[key]} and {name}: the same setting ({key}) given twice; give one")
        given[key] = name
        out[key] = _plain(value)
    return out


def _accepts_names(fn):
    """The function takes the command line's names as well as its own (ALIASES), and numpy values."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        return fn(*[_plain(a) if isinstance(a, (np.ndarray, np.generic)) else a for a in args],
                  **_names(kwargs))
    return wrapper


def _pandas():
    try:
        import pandas
    except ImportError:
        raise ImportError("as_frame=True needs pandas: install it (Debian: apt-get install python3-pandas; "
                          "else pip install pandas)") from None
    return pandas


def _frame(table: Mapping[str, np.ndarray]):
    """A table (column name -> numpy array) as a pandas DataFrame."""
    return _pandas().DataFrame(dict(table))


def scenario(kind: str = "column") -> dict:
    """The built-in default scenario of an experiment (column, bed or collision) as a dict."""
    return tomllib.loads(_core.default_scenario_toml(kind))


def _as_dict(sc: Any) -> dict:
    if sc is None:
        return scenario("column")
    if isinstance(sc, Mapping):
        return copy.deepcopy(_plain(sc))  # numpy values as Python's
    if isinstance(sc, (str, os.PathLike)):
        if str(sc) in _EXPERIMENTS:
            return scenario(str(sc))
        path = Path(sc)
        if not path.is_file():
            raise ParameterError(
                f"scenario = {sc}: neither a file nor an experiment (allowed: a dict, a TOML file, "
                f"{', '.join(_EXPERIMENTS)})")
        try:
            return tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as e:
            raise ParameterError(f"{path}: broken TOML: {e}") from None
    raise ParameterError(f"scenario: a {type(sc).__name__}; allowed: a dict, a TOML file's path, "
                         f"{', '.join(_EXPERIMENTS)} or None")


def _kind(d: Mapping) -> str:
    exp = d.get("experiment", {})
    kind = exp.get("kind") if isinstance(exp, Mapping) else None
    if kind is None and "collision" in d:
        return "collision"
    return kind if isinstance(kind, str) and kind in _EXPERIMENTS else "column"


def _with_overrides(sc: Any, overrides: Mapping[str, Any]) -> dict:
    d = _as_dict(sc)
    full = scenario(_kind(d))
    for key, value in overrides.items():
        if key in full and isinstance(value, Mapping):  # a section
            d.setdefault(key, {}).update(value)
            continue
        sections = [s for s, keys in full.items() if isinstance(keys, Mapping) and key in keys]
        if len(sections) == 1:
            d.setdefault(sections[0], {})[key] = value
        elif len(sections) > 1:
            raise ParameterError(
                f"{key}: a key of the sections {', '.join(sections)}; give it as "
                f"{sections[0]}={{'{key}': ...}}")
        else:
            known = sorted({k for keys in full.values() if isinstance(keys, Mapping) for k in keys})
            near = difflib.get_close_matches(key, known + list(full), n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise ParameterError(f"{key}: not a key of the {_kind(d)} scenario{hint} "
                                 f"(sections: {', '.join(full)})")
    return d


def _toml(d: Mapping) -> str:
    try:
        return tomli_w.dumps(_plain(d))
    except (TypeError, ValueError) as e:
        raise ParameterError(f"scenario: cannot be written as TOML ({e})") from None


def _message(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.startswith("shakedem: ")]
    return lines[-1][len("shakedem: "):] if lines else err.strip()


def _call(args: list[str]) -> str:
    """Runs `shakedem ARGS...` in this process; its stdout, or the exception of its exit code."""
    code, out, err = _core.call([str(a) for a in args], echo_progress)
    if code == 0:
        return out
    if code == 2:
        raise ParameterError(_message(err))
    if code == 3:
        raise SimulationError(_message(err))
    if code == 4:
        raise ToolError(_message(err))
    if code in (130, 143):
        raise KeyboardInterrupt(_message(err))
    raise RuntimeError(f"shakedem {' '.join(map(str, args))}: exit code {code}: {_message(err)}")


class _ScenarioFile:
    """The scenario as a checked TOML file in a temporary folder, for the command."""

    def __init__(self, sc: Any, overrides: Mapping[str, Any]):
        self.dict = _with_overrides(sc, overrides)
        self.text = _toml(self.dict)
        _core.check_scenario(self.text)
        self._dir = tempfile.TemporaryDirectory(prefix="shakedem_")
        self.path = Path(self._dir.name) / "scenario.toml"
        self.path.write_text(self.text)
        self.kind = _kind(self.dict)

    def value(self, section: str, key: str) -> Any:
        return self.dict.get(section, {}).get(key, scenario(self.kind)[section][key])

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._dir.cleanup()


@_accepts_names
def onset(scenario: Any = None, **overrides) -> dict:
    """The onset of a column (or bed) scenario: `shakedem onset --json` as a dict (SI units, keys as there)."""
    with _ScenarioFile(scenario, overrides) as f:
        return json.loads(_call(["onset", f.path, "--json"]))


def _column(cells: list[str]) -> np.ndarray:
    """A table column as numbers: int64 if every cell is an integer, float64 (empty: NaN), bool
    (true/false), else str."""
    try:
        return np.array([int(x) for x in cells], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(x) if x != "" else np.nan for x in cells], dtype=np.float64)
    except ValueError:
        pass
    if cells and all(x in ("true", "false") for x in cells):
        return np.array([x == "true" for x in cells], dtype=bool)
    return np.array(cells, dtype=str)


def read_table(path: str | os.PathLike, as_frame: bool = False):
    """A CSV table shakedem wrote as a dict of column name -> numpy array (int64, float64, bool or
    str); as_frame=True: a pandas DataFrame."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    table: dict[str, np.ndarray] = {}
    if rows:
        header, body = rows[0], rows[1:]
        table = {name: _column([r[c] if c < len(r) else "" for r in body]) for c, name in enumerate(header)}
    return _frame(table) if as_frame else table


_SUMMARIES = {"run.json": "summary", "onset.json": "onset_json", "reproduce.json": "reproduce_json"}


def _folder(dir: Path, folder: str | None, as_frame: bool = False) -> dict:
    if as_frame:
        _pandas()  # before reading: the error names the package
    out: dict[str, Any] = {"folder": folder}
    for csv_file in sorted(dir.glob("*.csv")):
        out[csv_file.stem] = read_table(csv_file, as_frame)
    for name, key in _SUMMARIES.items():
        if (dir / name).is_file():
            out[key] = json.loads((dir / name).read_text())
    return out


def _folder_kind(dir: Path) -> str | None:
    """The kind of result in DIR: its .shakedem-files' line `kind NAME`, or None."""
    try:
        lines = (dir / ".shakedem-files").read_text().splitlines()
    except OSError:
        return None
    for line in lines:
        word, _, rest = line.partition(" ")
        if word == "kind" and rest.strip():
            return rest.strip()
    return None


def load(folder: str | os.PathLike, as_frame: bool = False) -> dict:
    """A result folder shakedem wrote (run, sweep, states, reproduce, ...), read as run() returns it.

    Every CSV table as a dict of column name -> numpy array (as_frame=True: a pandas DataFrame) by
    its file's stem; run.json as "summary", onset.json as "onset_json", reproduce.json as
    "reproduce_json"; "folder" the folder; "kind" the kind of result (DIR/.shakedem-files' line
    `kind NAME`; None without that file)."""
    dir = Path(folder)
    if not dir.is_dir():
        raise FileNotFoundError(f"{os.fspath(folder)}: not a folder")
    out = _folder(dir, os.fspath(folder), as_frame)
    out["kind"] = _folder_kind(dir)
    return out


def _run_in(out: str | os.PathLike | None, args_for, as_frame: bool = False) -> dict:
    """Runs the command args_for(DIR) into `out`, or into a temporary folder read and removed."""
    if out is not None and os.fspath(out) == "":
        raise ValueError("out = '': an empty folder name; give a folder ('.' for this one)")
    if out is not None:
        if as_frame:
            _pandas()
        _call(args_for(Path(out)))
        return _folder(Path(out), os.fspath(out), as_frame)
    if as_frame:
        _pandas()
    with tempfile.TemporaryDirectory(prefix="shakedem_run_") as tmp:
        dir = Path(tmp) / "out"
        _call(args_for(dir))
        return _folder(dir, None, as_frame)


@_accepts_names
def run(scenario: Any = None, *, frequency_hz: float | None = None, out: str | os.PathLike | None = None,
        snapshots_s: list[float] | None = None, vtk_interval_s: float | None = None,
        checkpoint_interval_s: float | None = None, figures: bool = False, cache_dir: str | None = None,
        threads: int | None = None, as_frame: bool = False, **overrides) -> dict:
    """One run of a column, bed or collision scenario (`shakedem run`): its folder's tables.

    A column needs frequency_hz and its length, the key duration_s (of [onset]); a bed takes
    [bed_run] frequency_hz and duration_s unless frequency_hz is given; a collision runs its
    impact speeds. figures=True draws the figures too (gnuplot); as_frame=True: the tables as pandas
    DataFrames.
    """
    with _ScenarioFile(scenario, overrides) as f:
        args = ["run", f.path]
        if f.kind == "column":
            if frequency_hz is None:
                raise ParameterError("frequency_hz: required for a column run (the drive frequency f [Hz], > 0)")
            duration = f.value("onset", "duration_s")
            if not (isinstance(duration, (int, float)) and duration > 0):
                raise ParameterError(f"onset.duration_s = {duration} s: a column run needs its length, > 0 "
                                     "(run(..., duration_s=...))")
            args += ["--duration", repr(float(duration))]
        if frequency_hz is not None:
            args += ["--frequency", repr(float(frequency_hz))]
        if snapshots_s is not None:
            args += ["--snapshots", ",".join(repr(float(t)) for t in snapshots_s)]
        if vtk_interval_s is not None:
            args += ["--vtk", "--vtk-interval", repr(float(vtk_interval_s))]
        if checkpoint_interval_s is not None:
            args += ["--checkpoint-interval", repr(float(checkpoint_interval_s))]
        if cache_dir is not None:
            args += ["--cache-dir", os.fspath(cache_dir)]
        if threads is not None:
            args += ["--threads", str(int(threads))]
        if not figures:
            args.append("--no-figures")
        return _run_in(out, lambda dir: args + ["--out", dir], as_frame)


@_accepts_names
def resume(folder: str | os.PathLike, duration_s: float | None = None, figures: bool = False,
           as_frame: bool = False) -> dict:
    """Continues the run in `folder` from its checkpoint (`shakedem run --resume`), bit for bit."""
    args = ["run", "--resume", os.fspath(folder)]
    if duration_s is not None:
        args += ["--duration", repr(float(duration_s))]
    if not figures:
        args.append("--no-figures")
    if as_frame:
        _pandas()
    _call(args)
    return _folder(Path(folder), os.fspath(folder), as_frame)


@_accepts_names
def sweep(scenario: Any = None, *, amplitudes_m: list[float], count: list[int] = (2, 20),
          protocols: list[str] = ("ramp", "paper"), out: str | os.PathLike | None = None,
          jobs: int | None = None, as_frame: bool = False, **overrides) -> dict:
    """Onsets over column sizes x amplitudes x protocols (`shakedem sweep`): "onset" is onset.csv's table.

    count (or balls, as on the command line): the column sizes N. With out=, the folder is kept and
    a rerun computes only the points it lacks. as_frame=True: the tables as pandas DataFrames.
    """
    with _ScenarioFile(scenario, overrides) as f:
        args = ["sweep", f.path, "--balls", ",".join(str(int(n)) for n in count),
                "--amplitudes", ",".join(repr(float(a)) for a in amplitudes_m),
                "--protocols", ",".join(protocols)]
        if jobs is not None:
            args += ["--jobs", str(int(jobs))]
        return _run_in(out, lambda dir: args + ["--out", dir], as_frame)


@_accepts_names
def states(scenario: Any = None, *, gamma, frequency_hz=None, amplitude_m=None, count=None, grains=None,
           out: str | os.PathLike | None = None, jobs: int | None = None, ramp_periods: float | None = None,
           transient_periods: int | None = None, observe_periods: int | None = None, figures: bool = False,
           as_frame: bool = False, **overrides) -> dict:
    """The column or bed past its onset over a grid (`shakedem states`): "states" and "takeoff" tables.

    gamma: a list of values or "START:STOP:STEP"; hold frequency_hz or amplitude_m (exactly one: a
    number, a list or a range, the second axis); count (or balls, a column) or grains (a bed): a
    number, a list or a range, the third axis. Each row of the tables is one point (gamma, grains,
    frequency_hz). as_frame=True: the tables as pandas DataFrames.
    """
    def axis(value, one=lambda v: repr(float(v))):  # a number, a list or a "START:STOP:STEP" range
        if isinstance(value, str):
            return value
        return ",".join(one(v) for v in value) if hasattr(value, "__iter__") else one(value)

    with _ScenarioFile(scenario, overrides) as f:
        args = ["states", f.path, "--gamma", axis(gamma)]
        for option, value in (("--frequency", frequency_hz), ("--amplitude", amplitude_m)):
            if value is not None:
                args += [option, axis(value)]
        for option, value in (("--balls", count), ("--grains", grains)):
            if value is not None:
                args += [option, axis(value, lambda v: str(int(v)))]
        if ramp_periods is not None:
            args += ["--ramp-periods", repr(float(ramp_periods))]
        for option, value in (("--transient-periods", transient_periods), ("--observe-periods", observe_periods),
                              ("--jobs", jobs)):
            if value is not None:
                args += [option, str(int(value))]
        if not figures:
            args.append("--no-figures")
        return _run_in(out, lambda dir: args + ["--out", dir], as_frame)


class Simulation:
    """The engine of a column or bed scenario, stepped from Python.

        sim = shakedem.Simulation(frequency_hz=15, amplitude_m=2e-3)
        y = sim.positions_m[:, 1]       # a view: it follows the simulation
        sim.step(1000, observer=lambda s: print(s.time_s), every=100)

    positions_m, velocities_m_s, forces_n: (N, D) read-only numpy arrays that
    follow the simulation (take one once: it changes with step());
    angular_velocities_rad_s (N, 1) in 2D, (N, 3) in 3D; radii_m (N,). They
    are mirrors of the engine's arrays, refreshed after every step() call and
    before each observer call: Gear-5 writes each step's positions and
    velocities into spare arrays and swaps them in, so the engine's own memory
    moves between two buffers and a view of it would go stale. The cost is one
    copy per call, not per step. A column is built at its static
    equilibrium on the plate, driven at frequency_hz with the scenario's
    protocol envelope; a bed is settled first (or read from cache_dir).
    """

    @_accepts_names
    def __init__(self, scenario: Any = None, *, frequency_hz: float | None = None,
                 cache_dir: str | os.PathLike | None = None, **overrides):
        d = _with_overrides(scenario, overrides)
        f = float("nan") if frequency_hz is None else float(frequency_hz)  # NaN: not given
        self._core = _core.Simulation(_toml(d), f, "" if cache_dir is None else os.fspath(cache_dir))

    def step(self, n: int, observer=None, every: int = 1) -> int:
        """n time steps; observer(self) after every `every` steps. Returns the steps taken."""
        return self._core.step(int(n), None if observer is None else (lambda _: observer(self)), int(every))

    def __len__(self) -> int:
        return self._core.size

    def __repr__(self) -> str:
        c = self._core
        return f"<shakedem.Simulation {c.dimension}D, {c.size} grains, t = {c.time_s:.6g} s, dt = {c.dt_s:g} s>"


#: Simulation's read-only properties: the engine's state and parameters (python/src/core.cpp).
_SIMULATION_PROPERTIES = {
    "experiment": "column or bed",
    "dimension": "2 (discs) or 3 (spheres)",
    "size": "the number of grains N",
    "time_s": "simulated time t [s]",
    "dt_s": "the time step [s]",
    "steps": "time steps taken",
    "step_count": "time steps taken (as steps)",
    "frequency_hz": "the drive frequency f [Hz]",
    "amplitude_m": "the plate (floor) amplitude A [m]",
    "kinetic_energy_j": "the grains' kinetic energy [J]",
    "positions_m": "(N, D) positions [m], read-only",
    "velocities_m_s": "(N, D) velocities [m/s], read-only",
    "forces_n": "(N, D) forces [N], read-only",
    "angular_velocities_rad_s": "(N, 1) in 2D, (N, 3) in 3D: angular velocities [rad/s], read-only",
    "radii_m": "(N,) radii [m]",
}
for _name, _doc in _SIMULATION_PROPERTIES.items():
    setattr(Simulation, _name, property(lambda self, _n=_name: getattr(self._core, _n), doc=_doc))
del _name, _doc
