"""identify() and momentum(): identify.json and the momentum solution as dicts."""
import math

import pytest

import crashlab
from conftest import SCENARIOS

LAMP = SCENARIOS / "lamp-robot.yaml"


@pytest.mark.parametrize("controller", ["explorer", "fear"])
def test_identify_names_the_program_of_a_simulated_robot(controller, tmp_path):
    scenario = crashlab.load_scenario(LAMP)
    scenario["vehicles"][0]["controller"] = controller
    crashlab.simulate(scenario, out=tmp_path / "sim")
    result = crashlab.identify(tmp_path / "sim" / "trajectory.csv", LAMP)
    (vehicle,) = result["identify"]["vehicles"]
    assert vehicle["best"] == controller
    assert sum(h["weight"] for h in vehicle["ranking"]) == pytest.approx(1.0)
    assert result["tracks"] is None  # tracks in, none tracked
    assert f"best: {controller}" in result["brief_report"]


def test_momentum_solves_and_grades():
    problem = "datasets/homework/intersection.yaml"
    solved = crashlab.momentum(problem)
    bodies = solved["solution"]["bodies"]

    def momentum(phase):
        return [sum(b["mass_kg"] * b[phase]["speed_mps"]["value"] *
                    f(math.radians(b[phase]["heading_deg"]["value"])) for b in bodies)
                for f in (math.cos, math.sin)]

    assert momentum("after") == pytest.approx(momentum("before"), rel=1e-9)
    assert solved["grade"] is None and "8.5 m/s at 146 deg" in solved["words"]
    right = crashlab.momentum(problem, answer="car2: 8.46 m/s at 146.4 deg")
    assert right["grade"]["correct"]
    wrong = crashlab.momentum(problem, answer="car2: 8.46 m/s at -56.4 deg")
    assert not wrong["grade"]["correct"] and "north" in wrong["grade"]["slip"]


def test_an_unreadable_answer_names_the_option():
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.momentum("datasets/homework/intersection.yaml", answer="car9: fast")
    assert caught.value.field == "--answer"
