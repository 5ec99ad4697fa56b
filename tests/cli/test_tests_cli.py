"""``sclint tests``' command line: what it refuses, in one sentence, writing nothing
(the tests it writes are compiled and run by tests/integration/test_generated_tests.py)."""

from __future__ import annotations

from in_process import run
from paths import FACTS_CACHE
from sclint.cli import EXIT_FAILURE


def test_an_asynchronous_machine_is_said_to_be_untestable(capsys, tmp_path, in_root):
    output = tmp_path / "tour_test.cpp"
    argv = ["tests", "fixtures/document/async_motion.cpp", "--framework", "plain", "-o", str(output)]
    code, _, err = run(capsys, *argv, "--cache-dir", str(FACTS_CACHE))
    assert code == EXIT_FAILURE
    assert "machine 'AsyncMotion' cannot be tested: an asynchronous_state_machine lives inside" in err
    assert not output.exists()


def test_the_framework_and_the_output_are_required(capsys, in_root):
    code, _, err = run(capsys, "tests", "fixtures/document/keyboard.cpp")
    assert code == EXIT_FAILURE
    assert "the following arguments are required: --framework, -o" in err
    code, _, err = run(capsys, "tests", "fixtures/document/keyboard.cpp", "--framework", "cppunit", "-o", "t.cpp")
    assert code == EXIT_FAILURE and "invalid choice: 'cppunit'" in err
