"""quatcopter.load / parse: ScenarioError with the CLI's message and where."""

from __future__ import annotations

import pytest

import quatcopter
from conftest import REPO, run_cli


def cli_message(cli, path) -> str:
    """What `quatcopter check` prints for `path`, without `error: `."""
    p = run_cli(cli, "check", str(path), check=False)
    assert p.returncode == 1, p.stderr
    line = p.stderr.strip().splitlines()[0]
    assert line.startswith("error: ")
    return line[len("error: ") :]


BAD = [
    # (edit of the paper-circle file, key, line) — one of each kind.
    ("mass = 1.0", "mass = -2.0", "vehicle.mass"),
    ("mass = 1.0", "mass = \"heavy\"", "vehicle.mass"),
    ("mass = 1.0", "mass = 1.0\nmas = 2.0", "vehicle.mas"),
    ("[sim]", "[sim\n", None),
]


@pytest.mark.parametrize("old,new,key", BAD)
def test_bad_file_raises_scenario_error_as_the_cli_says(cli, tmp_path, old, new, key):
    text = (REPO / "scenarios" / "paper-circle.toml").read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(quatcopter.ScenarioError) as info:
        quatcopter.load(str(path))
    e = info.value
    assert str(e) == cli_message(cli, path)
    assert isinstance(e, ValueError)
    assert e.file == str(path)
    assert e.key == key
    assert isinstance(e.line, int) and e.line >= 1
    assert isinstance(e.column, int) and e.column >= 1
    assert e.message in str(e)
    # The same text through parse() says the same, with its own file name.
    with pytest.raises(quatcopter.ScenarioError) as again:
        quatcopter.parse(path.read_text(), str(path))
    assert str(again.value) == str(e)


def test_missing_file_and_unknown_name(cli, tmp_path):
    for arg in (str(tmp_path / "none.toml"), "no-such-builtin"):
        with pytest.raises(quatcopter.ScenarioError) as info:
            quatcopter.load(arg)
        assert str(info.value) == cli_message(cli, arg)
        assert info.value.file == arg
        assert info.value.line is None and info.value.key is None


def test_builtin_and_file_load_the_same_scenario():
    a = quatcopter.load("paper-circle")
    b = quatcopter.load(str(REPO / "scenarios" / "paper-circle.toml"))
    assert a.to_toml() == b.to_toml()
    assert a.name == b.name == "paper-circle"
    assert a.label == "paper-circle (built-in)"
    assert a.dt == 0.001 and a.duration == 60.0 and a.seed == 1
    assert a.mass == 1.0
    assert abs(a.hover_rotor_speed - (1.0 * a.gravity / 4 / 5e-6) ** 0.5) < 1e-9


def test_parse_round_trips_the_resolved_text():
    s = quatcopter.load("paper-loop")
    again = quatcopter.parse(s.to_toml(), "resolved.toml")
    assert again.to_toml() == s.to_toml()


def test_set_validates_as_the_file_would():
    s = quatcopter.load("paper-circle")
    s.set("vehicle.mass", 1.2)
    assert s.mass == 1.2
    assert abs(s.hover_rotor_speed - (1.2 * s.gravity / 4 / 5e-6) ** 0.5) < 1e-9
    for key, value, kind in [
        ("vehicle.mass", -1.0, quatcopter.ScenarioError),
        ("vehicle.mas", 1.0, quatcopter.ScenarioError),
        ("vehicle.mass", "heavy", quatcopter.ScenarioError),
        ("vehicle.mass", object(), TypeError),
    ]:
        with pytest.raises(kind) as info:
            s.set(key, value)
        if kind is quatcopter.ScenarioError:
            assert info.value.key is not None and info.value.key.startswith("vehicle.mas")
    assert s.mass == 1.2, "a rejected value leaves the scenario unchanged"
    assert quatcopter.run(s).summary["status"] == "ok"


def test_load_with_overrides_is_set_at_once():
    s = quatcopter.load("hover", overrides={"vehicle.mass": 1.2, "vehicle.motor.time_constant": 0.04})
    assert s.mass == 1.2
    # Defaults derived from the key follow it: √(m g / 4k).
    assert s.hover_rotor_speed == pytest.approx((1.2 * s.gravity / (4 * 5.0e-6)) ** 0.5, rel=1e-15)
    t = quatcopter.load("hover")
    t.set("vehicle.mass", 1.2)
    t.set("vehicle.motor.time_constant", 0.04)
    assert s.to_toml() == t.to_toml()
    p = quatcopter.parse(quatcopter.load("hover").to_toml(), "h.toml", overrides={"vehicle.mass": 1.2})
    assert p.mass == 1.2
    assert quatcopter.load("hover", overrides={}).to_toml() == quatcopter.load("hover").to_toml()


@pytest.mark.parametrize(
    "overrides,key,match",
    [
        ({"vehicle.mas": 1.2}, "vehicle.mas", "did you mean `vehicle.mass`"),
        ({"vehicle.mass": -1.0}, "vehicle.mass", "> 0"),
        ({"vehicle.inertia": 2.0}, "vehicle.inertia", "an array of 3 numbers"),
    ],
)
def test_bad_overrides_raise_as_set_does(overrides, key, match):
    with pytest.raises(quatcopter.ScenarioError, match=match) as e:
        quatcopter.load("hover", overrides=overrides)
    assert e.value.key == key
    assert e.value.file == "hover (built-in)"
    # Exactly what set says.
    s = quatcopter.load("hover")
    with pytest.raises(quatcopter.ScenarioError) as f:
        ((k, v),) = overrides.items()
        s.set(k, v)
    assert str(e.value) == str(f.value)
    assert (e.value.line, e.value.column) == (f.value.line, f.value.column)
    with pytest.raises(TypeError, match="dotted scenario key"):
        quatcopter.load("hover", overrides={1: 2.0})


def test_a_builtin_on_a_preset_vehicle():
    # `vehicle.preset` replaces the built-in's own vehicle by the preset.
    cf = quatcopter.load("hover", overrides={"vehicle.preset": "crazyflie-2.1"})
    assert cf.mass == pytest.approx(0.0306)
    assert cf.hover_rotor_speed == pytest.approx(1839.31, rel=1e-5)
    assert 'preset = "crazyflie-2.1"' in cf.to_toml()
    # ... with a figure of it changed, and flown.
    heavy = quatcopter.load(
        "hover", overrides={"vehicle.preset": "crazyflie-2.1", "vehicle.mass": 0.034}
    )
    assert heavy.mass == 0.034
    heavy.set("sim.duration", 2.0)
    r = quatcopter.run(heavy)
    assert r.status == "ok"
    # A bad name lists the presets.
    with pytest.raises(quatcopter.ScenarioError) as info:
        quatcopter.load("hover", overrides={"vehicle.preset": "crazyflie"})
    assert info.value.key == "vehicle.preset"
    assert '"x500"' in str(info.value)


def test_a_battery_in_the_log_and_the_summary():
    s = quatcopter.parse(
        """
[sim]
dt = 0.001
duration = 5.0

[vehicle]
preset = "crazyflie-2.1"

[vehicle.battery]

[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
""",
        "cf.toml",
    )
    r = quatcopter.run(s)
    for column in ("battery_v", "battery_soc", "battery_current"):
        assert column in r.log
    assert r.log["battery_soc"][-1] < r.log["battery_soc"][0]
    assert r.summary["battery_energy_used_wh"] > 0.0
    assert r.summary["battery_flight_time_left"] > 300.0
