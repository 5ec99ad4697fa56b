"""The C++ tests `sclint tests` writes (a transition tour of each machine), run with the
recorder: the recordings check with no unexplained step and take every reaction the
generated file says its sequences take.  Boost's StopWatch, Camera and Keyboard, each
test built with the plain framework (no test library) and run once."""

from __future__ import annotations

import json
import re

import pytest

from in_process import run
from paths import BOOST_EXAMPLES, FACTS_CACHE
from recorded_runs import Recorded, build_all, have_compilers
from sclint import cli

pytestmark = [
    pytest.mark.skipif(not have_compilers(), reason="recording a run needs g++"),
    pytest.mark.skipif(not BOOST_EXAMPLES.is_dir(), reason="libboost1.74-doc is not installed"),
]

#: Each machine: the sources sclint reads, and those the test links (the others it includes).
EXAMPLES = {
    "StopWatch": (["StopWatch/StopWatch.cpp"], []),
    "Camera": (
        ["Camera/Camera.cpp", "Camera/Configuring.cpp", "Camera/Main.cpp", "Camera/Shooting.cpp"],
        ["Camera/Camera.cpp", "Camera/Configuring.cpp"],
    ),
    "Keyboard": (["Keyboard/Keyboard.cpp"], []),
}
#: What the generated file says of each machine's sequences.
CLAIM = re.compile(r"^// (\S+): \d+ sequences?, \d+ events?; they take (\d+) of its (\d+) reactions\.$", re.M)


def sclint(capsys, *args: str) -> tuple[int, str, str]:
    return run(capsys, args[0], *args[1:2], "--cache-dir", str(FACTS_CACHE), *args[2:])


def test_generated_tests_run_with_the_recorder_take_every_reaction_they_say_they_take(capsys, tmp_path):
    programs = []
    claims = {}
    for name, (sources, linked) in EXAMPLES.items():
        test = tmp_path / "generated" / name / "test.cpp"
        test.parent.mkdir(parents=True)
        paths = [str(BOOST_EXAMPLES / source) for source in sources]
        code, _, err = run(
            capsys, "tests", "--cache-dir", str(FACTS_CACHE), "--framework", "plain", *paths, "-o", str(test)
        )
        assert code == cli.EXIT_CLEAN, err
        [(machine, taken, _)] = CLAIM.findall(test.read_text())
        claims[name] = (machine, int(taken))
        programs.append(Recorded(name, [test, *(BOOST_EXAMPLES / s for s in linked)], f"::{machine}", "machine"))
    built = build_all(programs, tmp_path / "build")
    for program in built:
        name = program.name
        recording = str(program.run(tmp_path / "runs" / name))
        paths = [str(BOOST_EXAMPLES / source) for source in EXAMPLES[name][0]]
        code, out, err = run(capsys, "trace", "check", "--cache-dir", str(FACTS_CACHE), recording, *paths)
        assert (code, out) == (cli.EXIT_CLEAN, ""), f"{name}: {out}{err}"
        code, out, err = run(
            capsys, "trace", "coverage", "--cache-dir", str(FACTS_CACHE), recording, *paths, "--format", "json"
        )
        assert code == cli.EXIT_CLEAN, err
        [figures] = json.loads(out)["machines"]
        machine, taken = claims[name]
        assert (figures["machine"], figures["reactions"]["covered"]) == (machine, taken), name
