"""fit(), track() and reconstruct(): reconstruction.json and simulation_fit.json as dicts,
tracks.csv as columns, and the tracks passed in memory giving what the files give."""
import csv

import numpy as np
import pytest

import crashlab
from conftest import TBONE

PUCKS = dict(video="datasets/real/pucks_collide/videos/PucksCollide.mp4",
             vehicles="datasets/vehicles/pucks.yaml")
PUCKS_TRK = dict(trk="datasets/real/pucks_collide/PucksCollide.trk", trk_unit="cm")


def test_columns_fit_as_their_file(tbone, tmp_path):
    """The trajectory's columns handed to fit() and its trajectory.csv read by fit() are the
    same tracks: the same reconstruction, to the last digit."""
    crashlab.simulate(TBONE, out=tmp_path / "sim")
    from_file = crashlab.fit(tmp_path / "sim" / "trajectory.csv", TBONE, out=tmp_path / "fit")
    from_columns = crashlab.fit(tbone["trajectory"], TBONE)
    assert from_columns["reconstruction"] == from_file["reconstruction"]
    assert (tmp_path / "fit" / "reconstruction.json").exists()
    assert from_file["simulation_fit"] is None


def test_the_window_fit_finds_the_simulated_impact(tbone):
    fit = crashlab.fit(tbone["trajectory"], TBONE)
    impact = fit["reconstruction"]["impact"]
    truth = tbone["events"]["collisions"][0]
    assert impact["t_s"] == pytest.approx(truth["t_s"], abs=0.01)
    # Window averages: short of the collision pulse, as docs/reconstruction.md says (the
    # robots push on after it), but of its size.
    for name in ("red", "blue"):
        dv = impact["delta_v_mps"][name]
        assert dv["interval_95"][0] <= dv["value"] <= dv["interval_95"][1]
        assert 0.5 * truth["delta_v_mps"][name] < dv["value"] <= truth["delta_v_mps"][name]
    assert "impact at t=" in fit["brief_report"]


def test_simulation_in_the_loop_covers_the_true_pulse(tbone):
    fit = crashlab.fit(tbone["trajectory"], TBONE, simulation=True, fit_restitution=True)
    pulse = fit["simulation_fit"]["impact"]
    truth = tbone["events"]["collisions"][0]
    assert pulse["method"] == "simulation in the loop"
    for name in ("red", "blue"):
        low, high = pulse["delta_v_mps"][name]["interval_95"]
        assert low <= truth["delta_v_mps"][name] <= high


def test_track_returns_the_columns_of_tracks_csv(tmp_path):
    tracked = crashlab.track(**PUCKS, **PUCKS_TRK, out=tmp_path / "track")
    with open(tmp_path / "track" / "tracks.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    columns = tracked["tracks"]
    assert list(columns) == list(rows[0])
    assert len(columns["t_s"]) == len(rows)
    assert list(columns["vehicle"]) == [r["vehicle"] for r in rows]
    x = np.array([float(r["x_m"]) if r["x_m"] else np.nan for r in rows])
    assert np.array_equal(columns["x_m"], x, equal_nan=True)
    assert sorted(tracked["vehicles"]) == ["blue", "red"]
    assert tracked["mode"] == "color"


def test_reconstruct_is_track_then_fit(tmp_path):
    """The tracks go from tracking to fitting in memory as the numbers tracks.csv holds, so a
    fit of track()'s columns reproduces reconstruct()'s impact."""
    progress = []
    whole = crashlab.reconstruct(**PUCKS, **PUCKS_TRK,
                                 progress=lambda stage, done, total: progress.append(stage))
    assert "tracking" in progress
    tracked = crashlab.track(**PUCKS, **PUCKS_TRK)
    for name, column in tracked["tracks"].items():
        assert np.array_equal(column, whole["tracks"][name], equal_nan=column.dtype.kind == "f")
    fitted = crashlab.fit(tracked["tracks"], PUCKS["vehicles"])
    # reconstruct() also fits the pucks by simulation in the loop: its impact
    # is the simulation's pulse, the kinematic windows' beside it.
    impact = whole["reconstruction"]["impact"]
    assert impact["method"] == "simulation in the loop"
    assert fitted["reconstruction"]["impact"] == impact["window_average"]
    # Air pucks: nothing but the collision acts, momentum is conserved.
    assert whole["reconstruction"]["impact"]["verdict_momentum"] == "conserved"


def test_an_exception_in_progress_stops_the_stage_and_writes_nothing(tmp_path):
    """What a Ctrl-C (KeyboardInterrupt, raised from the progress check) does: the stage stops,
    the exception reaches the caller, and nothing is left in or beside `out`."""
    def stop(stage, done, total):
        if done >= 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        crashlab.reconstruct(**PUCKS, **PUCKS_TRK, out=tmp_path / "out", progress=stop)
    assert list(tmp_path.iterdir()) == []
