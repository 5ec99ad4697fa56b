"""Programs of other people's machines, run with the recorder (sclint/trace.hpp).

Each program is a machine's own sources with its own main(), changed only where main()
drives the machine: the machine's calls go through a recorder
(``sclint::trace::recorder``; an asynchronous machine is created as
``sclint::trace::recorded< M >``), and the records go to ``run.sctrace`` in the folder
the program runs in.  A program that reads keys is given them on stdin.
``build_all`` compiles them side by side; g++ is the costly part, so ``built_once``
keeps the programs in a folder named by what went into them, which every test process
of a run (pytest-xdist's workers) and later runs share.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from paths import BOOST_EXAMPLES, FIXTURES, ROOT
from sclint.recording import INCLUDE_FOLDER

FLAGS = ["-std=c++17", "-O0", "-w", "-pthread", f"-I{INCLUDE_FOLDER}"]
LINK = ["-lboost_thread"]
#: What the changed main() writes to, declared first in the file that holds it.
PREAMBLE = '#include <sclint/trace.hpp>\n#include <fstream>\nstatic std::ofstream sclint_out( "run.sctrace" );\n'
#: The headers every program reads, precompiled once and given to every unit (-include).
PRELUDE = [
    "sclint/trace.hpp",
    *(
        f"boost/statechart/{name}.hpp"
        for name in (
            "asynchronous_state_machine custom_reaction deferral event fifo_scheduler in_state_reaction"
            " simple_state state state_machine termination transition"
        ).split()
    ),
    "boost/mpl/list.hpp",
    "fstream",
    "iostream",
]


@dataclass
class Recorded:
    """One program: its translation units (the first holds main()), how main() names
    the machine, and what it reads on stdin."""

    name: str
    sources: list[Path]
    machine: str = ""  # synchronous: the machine's class, as main() declares it
    variable: str = ""  # synchronous: main()'s variable of it
    stdin: str = ""
    #: main()'s file includes the other units, compiled as one: for a machine whose
    #: initiation needs its states' definitions where the scheduler creates it.
    unity: bool = False
    records_itself: bool = False  # a program of ours, whose main() drives a recorder already
    #: Other textual changes to main()'s file: (pattern, replacement), each must match.
    changes: list[tuple[str, str]] = field(default_factory=list)
    executable: Path | None = None
    errors: str = ""

    def changed_main(self) -> str:
        text = self.sources[0].read_text()
        if self.records_itself:
            return text
        if self.variable:
            declaration = rf"^(\s*){re.escape(self.machine)} {self.variable}( = [^;]*)?;$"
            recorder = rf"\g<0>\n\1sclint::trace::recorder< {self.machine} > sclint_rec( {self.variable}, sclint_out );"
            text, found = re.subn(declaration, recorder, text, flags=re.M)
            assert found, f"{self.name}: no line '{self.machine} {self.variable};' in main()"
            text, calls = re.subn(rf"\b{self.variable}\.(initiate|process_event)\(", r"sclint_rec.\1(", text)
            assert calls, f"{self.name}: main() makes no call on {self.variable}"
        else:  # asynchronous: the scheduler creates the recorded machine instead
            text = re.sub(
                r"create_processor< (\w+) >\(\s*\)",
                r"create_processor< sclint::trace::recorded< \1 > >( boost::ref( sclint_out ) )",
                text,
            )
            text, created = re.subn(
                r"create_processor< (\w+) >\((?!\s*boost::ref)",
                r"create_processor< sclint::trace::recorded< \1 > >( boost::ref( sclint_out ), ",
                text,
            )
            assert created or "recorded<" in text, f"{self.name}: main() creates no processor"
        for pattern, replacement in self.changes:
            text, found = re.subn(pattern, replacement, text)
            assert found, f"{self.name}: no '{pattern}'"
        units = "".join(f'#include "{unit}"\n' for unit in self.sources[1:]) if self.unity else ""
        return PREAMBLE + units + text

    def run(self, folder: Path) -> Path:
        """Runs the program in ``folder`` (fresh each time); its recording."""
        assert self.executable is not None, f"{self.name} did not build:\n{self.errors}"
        folder.mkdir(parents=True, exist_ok=True)
        done = subprocess.run(
            [str(self.executable)], input=self.stdin, cwd=folder, capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, f"{self.name}: exit {done.returncode}\n{done.stderr[-2000:]}"
        return folder / "run.sctrace"


def bundled(name: str, machine: str, variable: str, **how) -> Recorded:
    return Recorded(name, [FIXTURES / "document" / f"{name}.cpp"], machine, variable, **how)


#: The motion machines' main() advances their timers, which process the events that
#: expire on the machine it is given: the recorder's, so that they are recorded too.
THROUGH_THE_RECORDER = [(r"advance\( (\d+), motion \)", r"advance( \1, sclint_rec )")]


def boost_example(name: str, sources: list[str], **how) -> Recorded:
    return Recorded(name, [BOOST_EXAMPLES / source for source in sources], **how)


def programs() -> list[Recorded]:
    """The bundled machines whose main() drives them through their own calls (the two
    machines of two_machines.cpp are driven by their timers too, around any recorder),
    and four of Boost's examples, their keys fed."""
    return [
        bundled("traffic_light", "synchronous", "light"),
        bundled("keyboard", "Keyboard", "keyboard"),
        bundled("competition", "MainFSM", "robot"),
        bundled("line_follower", "LineFollower", "robot"),
        bundled("motion_new", "FSMMotion", "motion", changes=THROUGH_THE_RECORDER),
        bundled("motion_old", "FSMMotion", "motion", changes=THROUGH_THE_RECORDER),
        Recorded("async_motion", [FIXTURES / "document" / "async_motion.cpp"]),
        boost_example(
            "StopWatch",
            ["StopWatch/StopWatch.cpp"],
            machine="StopWatch",
            variable="stopWatch",
            stdin="s\nd\ns\nr\ns\ns\nr\ne\n",
        ),
        boost_example(
            "Camera",
            ["Camera/Main.cpp", "Camera/Camera.cpp", "Camera/Configuring.cpp", "Camera/Shooting.cpp"],
            machine="Camera",
            variable="myCamera",
            stdin="h\nf\nr\nc\nc\nh\nr\nf\nh\nf\nf\nr\ne\n",
        ),
        boost_example("Keyboard", ["Keyboard/Keyboard.cpp"], machine="Keyboard", variable="keyboard"),
        boost_example(
            "PingPong",
            ["PingPong/PingPong.cpp", "PingPong/Player.cpp"],
            stdin="p\ne\n",
            unity=True,  # Player overrides initiate_impl() where its states are defined
            # a million returns is the example's speed test: twenty are a game
            changes=[(r"noOfEvents = 1000000;", "noOfEvents = 20;")],
        ),
    ]


def build_all(recorded: list[Recorded], root: Path) -> list[Recorded]:
    """Each program compiled under ``root``, two at a time, after the precompiled
    prelude; one that does not build keeps g++'s errors."""
    root.mkdir(parents=True, exist_ok=True)
    prelude = root / "prelude.hpp"
    prelude.write_text("".join(f"#include <{header}>\n" for header in PRELUDE))
    subprocess.run(["g++", *FLAGS, "-x", "c++-header", str(prelude), "-o", f"{prelude}.gch"], check=True)

    def build(program: Recorded) -> Recorded:
        folder = root / program.name
        folder.mkdir(parents=True)
        main = folder / program.sources[0].name
        main.write_text(program.changed_main())
        units = [str(main), *([] if program.unity else map(str, program.sources[1:]))]
        include = ["-include", str(prelude), "-I", str(program.sources[0].parent)]
        executable = folder / "program"
        done = subprocess.run(
            ["g++", *FLAGS, *include, *units, "-o", str(executable), *LINK], capture_output=True, text=True
        )
        if done.returncode == 0:
            program.executable = executable
        else:
            program.errors = done.stderr[-4000:]
        return program

    with ThreadPoolExecutor(min(2, os.cpu_count() or 1)) as pool:
        return list(pool.map(build, recorded))


def have_compilers() -> bool:
    return shutil.which("g++") is not None


def built_once(recorded: list[Recorded]) -> list[Recorded]:
    """The programs built by ``build_all`` in .pytest_cache/sclint-recorded/<digest>, the
    digest of their sources, the recorder and the flags: built by the first process that
    asks, under a lock, and found there by the others."""
    digest = hashlib.sha256(repr((FLAGS, LINK, PRELUDE)).encode())
    digest.update((INCLUDE_FOLDER / "sclint" / "trace.hpp").read_bytes())
    for program in recorded:
        digest.update(program.changed_main().encode())
        for source in program.sources[1:]:
            digest.update(source.read_bytes())
    cache = ROOT / ".pytest_cache" / "sclint-recorded"
    cache.mkdir(parents=True, exist_ok=True)
    root = cache / digest.hexdigest()[:16]
    with open(cache / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if (root / "built").is_file():
            for program in recorded:
                executable = root / program.name / "program"
                program.executable = executable if executable.is_file() else None
                program.errors = "" if program.executable else "it did not build in the run that built the others"
            return recorded
        shutil.rmtree(root, ignore_errors=True)
        build_all(recorded, root)
        (root / "built").touch()
    return recorded
