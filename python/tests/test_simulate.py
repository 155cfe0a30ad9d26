"""load_scenario() and simulate(): the trajectory as numpy columns, events.json as a dict,
the same numbers and files as `crashlab simulate`, a scenario changed in Python."""
import math
import subprocess

import numpy as np
import pytest

import crashlab
from conftest import TBONE, crashlab_bin


def test_trajectory_columns_are_those_of_trajectory_csv(tbone):
    trajectory = tbone["trajectory"]
    assert list(trajectory) == [
        "t_s", "vehicle", "x_m", "y_m", "heading_deg", "vx_mps", "vy_mps", "omega_dps",
        "pwm_left", "pwm_right", "sensor_left", "sensor_right"]
    n = len(trajectory["t_s"])
    assert all(len(column) == n for column in trajectory.values())
    assert trajectory["x_m"].dtype == np.float64 and trajectory["pwm_left"].dtype == np.int64
    assert set(trajectory["vehicle"]) == set(tbone["vehicles"]) == {"red", "blue"}
    # 4 s at 100 rows a second, two vehicles.
    assert n == 2 * (4 * 100 + 1)


def test_the_trajectory_starts_where_the_scenario_says():
    scenario = crashlab.load_scenario(TBONE)
    trajectory = crashlab.simulate(scenario)["trajectory"]
    for v in scenario["vehicles"]:
        first = np.flatnonzero(trajectory["vehicle"] == v["name"])[0]
        assert trajectory["t_s"][first] == 0.0
        assert trajectory["x_m"][first] == pytest.approx(v["start"]["x_m"], abs=1e-6)
        assert trajectory["y_m"][first] == pytest.approx(v["start"]["y_m"], abs=1e-6)


def test_the_collision_conserves_momentum(tbone):
    """The contact impulse is equal and opposite: m dv the same on both robots, and the pair's
    momentum changes only by the floor's and the motors' impulse over the pulse."""
    masses = {v["name"]: v["mass_kg"] for v in crashlab.load_scenario(TBONE)["vehicles"]}
    (hit,) = tbone["events"]["collisions"]
    red, blue = hit["vehicles"]
    assert masses[red] * hit["delta_v_mps"][red] == pytest.approx(
        masses[blue] * hit["delta_v_mps"][blue], rel=1e-3)
    change = math.dist(hit["momentum_before_Ns"], hit["momentum_after_Ns"])
    assert change <= sum(hit["other_impulse_Ns"].values()) + 1e-6
    assert tbone["summary"]["collisions"] == 1


def test_a_scenario_dict_simulates_as_its_file(tbone):
    again = crashlab.simulate(crashlab.load_scenario(TBONE))
    for name, column in tbone["trajectory"].items():
        assert np.array_equal(column, again["trajectory"][name]), name
    assert again["events"] == tbone["events"]


def test_a_start_speed_changed_in_python_is_simulated(tbone):
    scenario = crashlab.load_scenario(TBONE)
    red = scenario["vehicles"][0]
    assert red["name"] == "red" and red["start"]["speed_mps"] == "cruise"
    red["start"]["speed_mps"] = 0.3  # slower than its cruise (~0.42 m/s)
    slower = crashlab.simulate(scenario)

    def start_speed(run):
        t = run["trajectory"]
        first = np.flatnonzero(t["vehicle"] == "red")[0]
        return math.hypot(t["vx_mps"][first], t["vy_mps"][first])

    assert start_speed(slower) == pytest.approx(0.3, abs=1e-3)
    assert start_speed(tbone) > 0.4


def test_a_heavier_striker_changes_the_other_more(tbone):
    """One impulse on both: with red twice blue's mass, blue's delta-v is twice red's."""
    scenario = crashlab.load_scenario(TBONE)
    scenario["vehicles"][0]["mass_kg"] = 2 * scenario["vehicles"][1]["mass_kg"]
    dv = crashlab.simulate(scenario)["events"]["collisions"][0]["delta_v_mps"]
    assert dv["blue"] == pytest.approx(2 * dv["red"], rel=1e-3)
    before = tbone["events"]["collisions"][0]["delta_v_mps"]
    assert before["blue"] == pytest.approx(before["red"], rel=1e-3)  # equal masses


def test_out_writes_the_files_of_crashlab_simulate(tmp_path):
    crashlab.simulate(TBONE, out=tmp_path / "py")
    written = sorted(p.name for p in (tmp_path / "py").iterdir())
    assert written == ["events.json", "scenario.resolved.yaml", "trajectory.csv"]
    binary = crashlab_bin()
    if binary is None:
        pytest.skip("CRASHLAB_BIN not set: no executable to compare with")
    subprocess.run([binary, "simulate", str(TBONE), "--out", str(tmp_path / "cli"), "-q"],
                   check=True)
    for name in written:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
