"""Options read as a user means them, and refused in one sentence that says why."""

from __future__ import annotations

import pytest

from sclint.cli import EXIT_FAILURE, main


@pytest.fixture
def source(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.cpp").write_text("int main() { return 0; }\n")
    return tmp_path / "a.cpp"


@pytest.mark.parametrize(
    ("option", "said"),
    [
        (["--tu-timeout", "-1"], "argument --tu-timeout: must be more than 0 seconds, not -1"),
        (["--tu-timeout", "0"], "argument --tu-timeout: must be more than 0 seconds, not 0"),
        (["--tu-timeout", "nan"], "argument --tu-timeout: must be more than 0 seconds, not nan"),
        (["--tu-timeout", "soon"], "argument --tu-timeout: 'soon' is not a number of seconds"),
        (["--jobs", "0"], "argument -j/--jobs: must be at least 1, not 0"),
        (["--jobs", "two"], "argument -j/--jobs: 'two' is not a whole number"),
    ],
)
def test_a_number_out_of_range_is_refused_before_anything_is_analysed(source, capsys, option, said):
    assert main(["check", "a.cpp", *option]) == EXIT_FAILURE
    assert capsys.readouterr().err == f"sclint: error: {said}\n"


def test_an_output_below_a_file_names_the_file_in_the_way(source, capsys):
    (source.parent / "CMakeLists.txt").write_text("")
    for output in ("CMakeLists.txt/x.svg", "CMakeLists.txt/deeper/x.svg"):
        assert main(["check", "a.cpp", "-o", output]) == EXIT_FAILURE
        said = f"sclint: error: cannot write {output}: CMakeLists.txt is a file, not a folder\n"
        assert capsys.readouterr().err.startswith(said)


def test_an_output_in_a_folder_that_takes_no_new_file_says_so(source, capsys):
    assert main(["check", "a.cpp", "-o", "/proc/version"]) == EXIT_FAILURE
    said = "sclint: error: cannot write /proc/version: cannot create a file in /proc ("
    assert capsys.readouterr().err.startswith(said)


def test_the_report_s_help_says_its_output_is_required(capsys):
    with pytest.raises(SystemExit):
        main(["report", "--help"])
    assert "(required; - writes to stdout)" in " ".join(capsys.readouterr().out.split())
