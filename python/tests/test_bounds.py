"""Bounds before work from Python (issue 33, classes 4 and 5): a scenario nested
deeper than the TOML parser's recursion survives raises instead of killing the
interpreter; Simulation.step refuses more steps than one run may take."""
import pytest

import shakedem
from shakedem import _core


def test_check_scenario_refuses_deep_nesting_instead_of_crashing():
    deep = "[" + ".".join(["a"] * 50000) + "]\n"
    with pytest.raises(shakedem.ParameterError, match=r"nested 50000 levels deep .*at most 64 allowed"):
        _core.check_scenario(deep)
    key = "[grains]\n" + ".".join(["a"] * 50000) + " = 1\n"
    with pytest.raises(shakedem.ParameterError, match=r":2: nested 50001 levels deep"):
        _core.check_scenario(key)
    _core.check_scenario(_core.default_scenario_toml("bed"))  # an ordinary scenario still passes


def test_step_is_capped_at_the_most_steps_of_one_run():
    sim = shakedem.Simulation(frequency_hz=15.0, count=2, amplitude_m=1e-3, protocol="paper")
    with pytest.raises(shakedem.ParameterError, match=r"n = 1e\+18 steps: must be an integer in \[0, 10\^12\]"):
        sim.step(10**18)
    assert sim.steps == 0
    assert sim.step(10) == 10
