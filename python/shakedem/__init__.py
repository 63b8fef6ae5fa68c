"""shakedem from Python: the commands as functions, scenarios as dicts.

    import shakedem
    r = shakedem.onset(count=20, amplitude_m=1e-3, protocol="paper")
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
- ``Simulation(scenario=None, *, frequency_hz=None, **overrides)``: the engine,
  stepped from Python, its state as numpy arrays that follow it.

Calls run one at a time (the output capture and the Ctrl-C handler are the
process's): threads calling at once wait for each other.

A scenario is a dict with the TOML file's sections and keys (the units are in
the key names), a path to a TOML file, an experiment's name ("column", "bed",
"collision") or None (the paper's column). Overrides are scenario keys: a key
alone (``amplitude_m=1e-3``) where its name is found in one section only, or a
section as a dict (``contact={"friction": 0.3}``). Bad input raises
ParameterError with the command line's message; Ctrl-C raises
KeyboardInterrupt once the command has stopped (a folder keeps what finished,
as on the command line).
"""

from __future__ import annotations

import copy
import csv
import difflib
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
    "version",
]

ParameterError = _core.ParameterError
SimulationError = _core.SimulationError
ToolError = _core.ToolError
version = _core.version

#: Copy the commands' progress lines (their stderr) to this process's stderr as they come.
echo_progress = True

_EXPERIMENTS = ("column", "bed", "collision")


def scenario(kind: str = "column") -> dict:
    """The built-in default scenario of an experiment (column, bed or collision) as a dict."""
    return tomllib.loads(_core.default_scenario_toml(kind))


def _as_dict(sc: Any) -> dict:
    if sc is None:
        return scenario("column")
    if isinstance(sc, Mapping):
        return copy.deepcopy(dict(sc))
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
        return tomli_w.dumps(d)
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


def read_table(path: str | os.PathLike) -> dict:
    """A CSV table shakedem wrote as a dict of column name -> numpy array (int64, float64, bool or str)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    return {name: _column([r[c] if c < len(r) else "" for r in body]) for c, name in enumerate(header)}


def _folder(dir: Path, folder: str | None) -> dict:
    out: dict[str, Any] = {"folder": folder}
    for csv_file in sorted(dir.glob("*.csv")):
        out[csv_file.stem] = read_table(csv_file)
    for name in ("run.json", "onset.json"):
        if (dir / name).is_file():
            out["summary" if name == "run.json" else "onset_json"] = json.loads((dir / name).read_text())
    return out


def _run_in(out: str | os.PathLike | None, args_for) -> dict:
    """Runs the command args_for(DIR) into `out`, or into a temporary folder read and removed."""
    if out is not None and os.fspath(out) == "":
        raise ValueError("out = '': an empty folder name; give a folder ('.' for this one)")
    if out is not None:
        _call(args_for(Path(out)))
        return _folder(Path(out), os.fspath(out))
    with tempfile.TemporaryDirectory(prefix="shakedem_run_") as tmp:
        dir = Path(tmp) / "out"
        _call(args_for(dir))
        return _folder(dir, None)


def run(scenario: Any = None, *, frequency_hz: float | None = None, out: str | os.PathLike | None = None,
        snapshots_s: list[float] | None = None, vtk_interval_s: float | None = None,
        checkpoint_interval_s: float | None = None, figures: bool = False, cache_dir: str | None = None,
        threads: int | None = None, **overrides) -> dict:
    """One run of a column, bed or collision scenario (`shakedem run`): its folder's tables.

    A column needs frequency_hz and its length, the key duration_s (of [onset]); a bed takes
    [bed_run] frequency_hz and duration_s unless frequency_hz is given; a collision runs its
    impact speeds. figures=True draws the figures too (gnuplot).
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
        return _run_in(out, lambda dir: args + ["--out", dir])


def resume(folder: str | os.PathLike, duration_s: float | None = None, figures: bool = False) -> dict:
    """Continues the run in `folder` from its checkpoint (`shakedem run --resume`), bit for bit."""
    args = ["run", "--resume", os.fspath(folder)]
    if duration_s is not None:
        args += ["--duration", repr(float(duration_s))]
    if not figures:
        args.append("--no-figures")
    _call(args)
    return _folder(Path(folder), os.fspath(folder))


def sweep(scenario: Any = None, *, amplitudes_m: list[float], balls: list[int] = (2, 20),
          protocols: list[str] = ("ramp", "paper"), out: str | os.PathLike | None = None,
          jobs: int | None = None, **overrides) -> dict:
    """Onsets over column sizes x amplitudes x protocols (`shakedem sweep`): "onset" is onset.csv's table.

    With out=, the folder is kept and a rerun computes only the points it lacks.
    """
    with _ScenarioFile(scenario, overrides) as f:
        args = ["sweep", f.path, "--balls", ",".join(str(int(n)) for n in balls),
                "--amplitudes", ",".join(repr(float(a)) for a in amplitudes_m),
                "--protocols", ",".join(protocols)]
        if jobs is not None:
            args += ["--jobs", str(int(jobs))]
        return _run_in(out, lambda dir: args + ["--out", dir])


def states(scenario: Any = None, *, gamma, frequency_hz=None, amplitude_m=None, balls=None, grains=None,
           out: str | os.PathLike | None = None, jobs: int | None = None, ramp_periods: float | None = None,
           transient_periods: int | None = None, observe_periods: int | None = None, figures: bool = False,
           **overrides) -> dict:
    """The column or bed past its onset over a grid (`shakedem states`): "states" and "takeoff" tables.

    gamma: a list of values or "START:STOP:STEP"; hold frequency_hz or amplitude_m (exactly one: a
    number, a list or a range, the second axis); balls (a column) or grains (a bed): a number, a list
    or a range, the third axis. Each row of the tables is one point (gamma, grains, frequency_hz).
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
        for option, value in (("--balls", balls), ("--grains", grains)):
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
        return _run_in(out, lambda dir: args + ["--out", dir])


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

    def __init__(self, scenario: Any = None, *, frequency_hz: float | None = None,
                 cache_dir: str | os.PathLike = "results/cache", **overrides):
        d = _with_overrides(scenario, overrides)
        f = float("nan") if frequency_hz is None else float(frequency_hz)  # NaN: not given
        self._core = _core.Simulation(_toml(d), f, os.fspath(cache_dir))

    def step(self, n: int, observer=None, every: int = 1) -> int:
        """n time steps; observer(self) after every `every` steps. Returns the steps taken."""
        return self._core.step(int(n), None if observer is None else (lambda _: observer(self)), int(every))

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._core, name)

    def __repr__(self) -> str:
        c = self._core
        return f"<shakedem.Simulation {c.dimension}D, {c.size} grains, t = {c.time_s:.6g} s, dt = {c.dt_s:g} s>"
