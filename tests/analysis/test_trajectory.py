"""The mean wind of a run's wind.csv (the arrow of the trajectory figures)."""

from ptetc_fdm.analysis.trajectory import mean_wind

HEADER = "t_s,uav,wind_n_mps,wind_e_mps\n"


def test_mean_wind_of_a_run_and_of_a_stopped_one(tmp_path):
    assert mean_wind(tmp_path) is None
    (tmp_path / "wind.csv").write_text(HEADER + "0,1,1,2\n0,2,3,4\n")
    assert mean_wind(tmp_path) == (2.0, 3.0)
    # before: an inf or nan row made the figure code divide inf by inf (a RuntimeWarning on stderr)
    (tmp_path / "wind.csv").write_text(HEADER + "0,1,1,2\n0.001,1,inf,nan\n")
    assert mean_wind(tmp_path) is None
