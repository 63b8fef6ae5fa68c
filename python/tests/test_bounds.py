"""Bounds before work from Python (issue 33, class 4): a scenario nested
deeper than the TOML parser's recursion survives raises instead of killing the
interpreter."""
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

