"""Bad input raises crashlab.InputError (a ValueError) naming the file, the line and the
field, and writes nothing."""
import numpy as np
import pytest

import crashlab
from conftest import TBONE


def test_a_bad_value_in_a_file_names_file_line_and_field(tmp_path):
    text = TBONE.read_text()
    line = text.splitlines().index("    mass_kg: 0.6") + 1
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("    mass_kg: 0.6", "    mass_kg: -0.6", 1))
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.simulate(bad, out=tmp_path / "out")
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.field) == (str(bad), line, "vehicles[0].mass_kg")
    assert "expected a number" in e.message and str(bad) in str(e)
    assert not (tmp_path / "out").exists()


def test_a_bad_value_in_a_dict_names_the_field():
    scenario = crashlab.load_scenario(TBONE)
    scenario["vehicles"][1]["mass_kg"] = -1
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.simulate(scenario)
    assert (caught.value.file, caught.value.line) == ("scenario (a dict)", 0)
    assert caught.value.field == "vehicles[1].mass_kg"


def test_what_json_cannot_hold_is_refused_by_its_path():
    scenario = crashlab.load_scenario(TBONE)
    scenario["vehicles"][0]["start"]["x_m"] = {1, 2}
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.simulate(scenario)
    assert caught.value.field == "vehicles[0].start.x_m"
    scenario["vehicles"][0]["start"]["x_m"] = float("nan")
    with pytest.raises(crashlab.InputError, match="finite"):
        crashlab.simulate(scenario)


def test_a_missing_file_names_it():
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.fit("no-such-tracks.csv", TBONE)
    assert caught.value.file == "no-such-tracks.csv"


def test_an_output_that_is_a_file_names_the_option(tmp_path):
    (tmp_path / "file").write_text("keep me")
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.simulate(TBONE, out=tmp_path / "file")
    assert (caught.value.file, caught.value.field) == ("", "--out")
    assert (tmp_path / "file").read_text() == "keep me"


def test_tracks_columns_of_unequal_length_name_the_column(tbone):
    tracks = dict(tbone["trajectory"])
    tracks["y_m"] = tracks["y_m"][:-1]
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.fit(tracks, TBONE)
    assert (caught.value.file, caught.value.field) == ("tracks (columns)", "y_m")


def test_a_bad_track_value_names_the_column(tbone):
    tracks = dict(tbone["trajectory"])
    tracks["x_m"] = np.where(np.arange(len(tracks["x_m"])) == 5, np.inf, tracks["x_m"])
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.fit(tracks, TBONE)
    assert caught.value.file == "tracks (columns)" and caught.value.field == "x_m"


def test_a_video_that_is_not_there(tmp_path):
    with pytest.raises(crashlab.InputError) as caught:
        crashlab.track(tmp_path / "none.mp4", "datasets/vehicles/pucks.yaml",
                       camera="camera.yaml", out=tmp_path / "out")
    assert caught.value.file or caught.value.field
    assert not (tmp_path / "out").exists()
