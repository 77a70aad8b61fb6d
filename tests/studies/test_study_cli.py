"""study_cli.py: the command line of the study modules; a bad --out is one line."""

import pytest

from ptetc_fdm.studies import actuators, realistic


@pytest.mark.parametrize("study", [actuators, realistic])
def test_collect_only_without_the_runs_is_one_line_and_exit_2(study, tmp_path, capsys):
    missing = tmp_path / "never-run"
    assert study.main(["--collect-only", "--out", str(missing)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.strip().splitlines() == [
        f"ptetc: error: {missing}: no such directory (run the study without --collect-only first)"]
    assert not missing.exists()
