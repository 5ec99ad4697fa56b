"""``sclint diff``: real git repositories made here, one commit as the base, the working
tree (or a second commit) as the head, compared through the real command line."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path
from xml.etree import ElementTree

import pytest

from paths import FACTS_CACHE
from renderers import assert_mermaid_draws, mermaid_blocks
from sclint.analyzer import Request, analyze
from sclint.cli import main
from sclint.reporters.mermaid import FRONT_MATTER

HEADERS = """\
#include <boost/statechart/state_machine.hpp>
#include <boost/statechart/simple_state.hpp>
#include <boost/statechart/event.hpp>
#include <boost/statechart/transition.hpp>
#include <boost/statechart/custom_reaction.hpp>
#include <boost/mpl/list.hpp>

namespace sc = boost::statechart;
"""

#: A door: closed and open, each event leads to the other state.
DOOR = (
    HEADERS
    + """\
struct EvOpen : sc::event< EvOpen > {};
struct EvClose : sc::event< EvClose > {};
struct Closed;
struct Opened;
struct Door : sc::state_machine< Door, Closed > {};
struct Closed : sc::simple_state< Closed, Door > {
  typedef sc::transition< EvOpen, Opened > reactions;
};
struct Opened : sc::simple_state< Opened, Door > {
  typedef sc::transition< EvClose, Closed > reactions;
};
"""
)


def git(repo: Path, *args: str) -> str:
    done = subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, check=True)
    return done.stdout.strip()


@pytest.fixture
def repo(tmp_path, monkeypatch):
    """An empty git repository as the current folder; files written with ``write``."""
    folder = tmp_path / "repo"
    folder.mkdir()
    git(folder, "init", "-q")
    git(folder, "config", "user.email", "dev@example.org")
    git(folder, "config", "user.name", "Dev")
    git(folder, "config", "commit.gpgsign", "false")
    monkeypatch.chdir(folder)
    return folder


def commit(repo: Path, files: dict[str, str | None], message: str = "change") -> str:
    """Write (None: delete) the files and commit them; the commit's hash."""
    write(repo, files)
    git(repo, "add", "-A")
    git(repo, "commit", "-q", "--allow-empty", "-m", message)
    return git(repo, "rev-parse", "HEAD")


def write(repo: Path, files: dict[str, str | None]) -> None:
    for name, text in files.items():
        path = repo / name
        if text is None:
            path.unlink()
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)


def diff(capsys, *args: str) -> tuple[int, str, str]:
    """The command's exit code, output and errors; its cache is the run's shared one, rooted
    at each side's checkout, so the door most tests begin with is parsed once a run."""
    code = main(["diff", "--cache-dir", str(FACTS_CACHE), *args])
    out, err = capsys.readouterr()
    return code, out, err


def diff_json(capsys, *args: str) -> dict:
    code, out, err = diff(capsys, "--format", "json", *args)
    assert code == 0, err
    data = json.loads(out)
    assert data["schema"] == "sclint-diff/2"
    return data


def only_machine(data: dict) -> dict:
    assert len(data["machines"]) == 1, data["machines"]
    return data["machines"][0]


def reaction(state, event, targets, kind="transition", action=None) -> dict:
    return {"state": state, "kind": kind, "event": event, "targets": targets, "action": action}


def test_a_state_and_its_transitions_added(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    locked = DOOR.replace("struct Opened;", "struct Opened;\nstruct Locked;\nstruct EvLock : sc::event< EvLock > {};")
    locked = locked.replace(
        "typedef sc::transition< EvOpen, Opened > reactions;",
        "typedef boost::mpl::list< sc::transition< EvOpen, Opened >, sc::transition< EvLock, Locked > > reactions;",
    )
    locked += "struct Locked : sc::simple_state< Locked, Door > {\n"
    locked += "  typedef sc::transition< EvLock, Closed > reactions;\n};\n"
    write(repo, {"door.cpp": locked})
    data = diff_json(capsys, "--base", "HEAD")
    assert (data["base"], data["head"]) == ("HEAD", "working tree")
    machine = only_machine(data)
    assert (machine["name"], machine["change"]) == ("Door", "changed")
    assert machine["states"] == {"added": ["Locked"], "removed": [], "renamed": [], "changed": []}
    assert machine["reactions"] == {
        "added": [reaction("Closed", "EvLock", ["Locked"]), reaction("Locked", "EvLock", ["Closed"])],
        "removed": [],
        "changed": [],
    }
    assert machine["findings"] == {"new": [], "fixed": []}


def test_a_transition_removed_and_the_state_it_made_reachable(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"door.cpp": DOOR.replace("typedef sc::transition< EvOpen, Opened > reactions;", "")})
    code, out, err = diff(capsys, "--base", "HEAD")
    assert code == 0, err
    assert "  - reaction Closed: transition EvOpen -> Opened" in out.splitlines()
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["reactions"]["removed"] == [reaction("Closed", "EvOpen", ["Opened"])]
    assert machine["reactions"]["added"] == machine["reactions"]["changed"] == []
    # what the removal did: Opened is unreachable now, and Closed reacts to nothing
    assert {f["rule"] for f in machine["findings"]["new"]} == {"SC101", "SC102", "SC202"}
    assert [f["subject"] for f in machine["findings"]["new"] if f["rule"] == "SC101"] == ["Opened"]
    assert machine["findings"]["fixed"] == []


def test_a_renamed_state_is_renamed_and_the_reactions_that_name_it_are_unchanged(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"door.cpp": DOOR.replace("Opened", "Ajar")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    renamed = [{"base": "Opened", "head": "Ajar"}]
    assert machine["states"] == {"added": [], "removed": [], "renamed": renamed, "changed": []}
    assert machine["reactions"] == {"added": [], "removed": [], "changed": []}
    code, out, err = diff(capsys, "--base", "HEAD")
    assert out.splitlines() == [
        "sclint diff HEAD -> working tree: 1 machine differs (1 changed)",
        "Door (changed)",
        "  ~ state Opened renamed Ajar",
    ]


def test_a_renamed_state_whose_reactions_changed_too_is_removed_and_added(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    renamed = DOOR.replace("Opened", "Ajar").replace(
        "sc::transition< EvClose, Closed >", "sc::transition< EvOpen, Closed >"
    )
    write(repo, {"door.cpp": renamed})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["states"] == {"added": ["Ajar"], "removed": ["Opened"], "renamed": [], "changed": []}
    assert machine["reactions"]["added"] == [
        reaction("Ajar", "EvOpen", ["Closed"]),
        reaction("Closed", "EvOpen", ["Ajar"]),
    ]
    assert machine["reactions"]["removed"] == [
        reaction("Closed", "EvOpen", ["Opened"]),
        reaction("Opened", "EvClose", ["Closed"]),
    ]


def test_a_renamed_state_with_an_action_and_a_plain_twin_of_one_reaction(repo, capsys):
    """One event, one target, with and without an action: told apart by the action alone
    (the property test of test_diff_model.py found no action beside one crashing)."""
    chimes = DOOR.replace(
        "struct Door : sc::state_machine< Door, Closed > {};",
        "struct Door : sc::state_machine< Door, Closed > { void ring( const EvClose & ) {} };",
    ).replace(
        "typedef sc::transition< EvClose, Closed > reactions;",
        "typedef boost::mpl::list< sc::transition< EvClose, Closed >,\n"
        "    sc::transition< EvClose, Closed, Door, &Door::ring > > reactions;",
    )
    commit(repo, {"door.cpp": chimes})
    write(repo, {"door.cpp": chimes.replace("Opened", "Ajar")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["states"]["renamed"] == [{"base": "Opened", "head": "Ajar"}]


def test_two_states_that_could_each_be_the_renamed_one_stay_removed_and_added(repo, capsys):
    twins = DOOR.replace(
        "struct Door : sc::state_machine< Door, Closed > {};",
        "struct Door : sc::state_machine< Door, Closed > {};\n"
        "struct Spare : sc::simple_state< Spare, Door > {};\nstruct Other : sc::simple_state< Other, Door > {};",
    )
    commit(repo, {"door.cpp": twins})
    write(repo, {"door.cpp": twins.replace("Spare", "Extra").replace("Other", "Another")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["states"] == {
        "added": ["Another", "Extra"],
        "removed": ["Other", "Spare"],
        "renamed": [],
        "changed": [],
    }


def test_a_reaction_whose_target_changed(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"door.cpp": DOOR.replace("sc::transition< EvOpen, Opened >", "sc::transition< EvOpen, Closed >")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    # the targets are part of what a reaction is: another target, another reaction
    assert machine["reactions"]["removed"] == [reaction("Closed", "EvOpen", ["Opened"])]
    assert machine["reactions"]["added"] == [reaction("Closed", "EvOpen", ["Closed"])]
    assert [f["subject"] for f in machine["findings"]["new"] if f["rule"] == "SC101"] == ["Opened"]


def test_a_changed_action_and_list_order_change_the_reaction(repo, capsys):
    two = DOOR.replace(
        "typedef sc::transition< EvOpen, Opened > reactions;",
        "void ring( const EvOpen & ) {}\n  void knock( const EvOpen & ) {}\n"
        "  typedef boost::mpl::list< sc::transition< EvOpen, Opened, Closed, &Closed::ring >,"
        " sc::transition< EvClose, Opened > > reactions;",
    )
    commit(repo, {"door.cpp": two})
    write(repo, {"door.cpp": two.replace("&Closed::ring", "&Closed::knock")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["reactions"]["added"] == machine["reactions"]["removed"] == []
    [changed] = machine["reactions"]["changed"]
    assert (changed["state"], changed["event"], changed["action"]) == ("Closed", "EvOpen", "Closed::knock")
    assert changed["base"]["action"] == "Closed::ring"

    reordered = two.replace(
        "sc::transition< EvOpen, Opened, Closed, &Closed::ring >, sc::transition< EvClose, Opened >",
        "sc::transition< EvClose, Opened >, sc::transition< EvOpen, Opened, Closed, &Closed::ring >",
    )
    write(repo, {"door.cpp": reordered})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    moved = {(r["event"], r["base"]["position"], r["position"]) for r in machine["reactions"]["changed"]}
    assert moved == {("EvOpen", 0, 1), ("EvClose", 1, 0)}


def test_a_machine_added(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"lamp.cpp": DOOR.replace("Door", "Lamp").replace("Ev", "Lamp")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert (machine["name"], machine["change"]) == ("Lamp", "added")
    assert machine["states"]["added"] == ["Closed", "Opened"]
    assert len(machine["reactions"]["added"]) == 2


def test_a_machine_deleted(repo, capsys):
    commit(repo, {"door.cpp": DOOR, "lamp.cpp": DOOR.replace("Door", "Lamp").replace("Ev", "Lamp")})
    write(repo, {"lamp.cpp": None})
    code, out, err = diff(capsys, "--base", "HEAD")
    assert code == 0, err
    assert out.splitlines()[:2] == ["sclint diff HEAD -> working tree: 1 machine differs (1 removed)", "Lamp (removed)"]
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert (machine["name"], machine["change"]) == ("Lamp", "removed")
    assert machine["states"]["removed"] == ["Closed", "Opened"]


def test_a_change_only_in_comments_is_an_empty_diff(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(
        repo, {"door.cpp": "// the front door\n" + DOOR.replace("struct Closed;", "struct Closed;  // locked at night")}
    )
    code, out, err = diff(capsys, "--base", "HEAD")
    assert (code, out) == (0, "sclint diff HEAD -> working tree: no machine changed\n"), err
    assert diff_json(capsys, "--base", "HEAD")["machines"] == []


def test_a_machine_moved_to_another_file_is_unchanged(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"door.cpp": None, "src/entrance.cpp": "\n\n" + DOOR})
    assert diff_json(capsys, "--base", "HEAD")["machines"] == []


def test_a_header_change_that_two_translation_units_see(repo, capsys):
    """Through a compile database outside git (build/ is ignored): its paths name the
    working tree, and the base is analysed with them moved onto its checkout."""
    uses = "#include <door/door.hpp>\nvoid {}() {{}}\n"  # found only through the database's -I
    header = "include/door/door.hpp"
    commit(
        repo,
        {
            ".gitignore": "build/\n",
            header: "#pragma once\n" + DOOR,
            "a.cpp": uses.format("a"),
            "b.cpp": uses.format("b"),
        },
    )
    database = [
        {"directory": str(repo), "file": name, "arguments": ["c++", "-std=c++17", f"-I{repo}/include", "-c", name]}
        for name in ("a.cpp", "b.cpp")
    ]
    write(repo, {"build/compile_commands.json": json.dumps(database)})
    write(
        repo,
        {
            header: "#pragma once\n"
            + DOOR.replace("sc::transition< EvClose, Closed >", "sc::transition< EvOpen, Closed >")
        },
    )
    machine = only_machine(diff_json(capsys, "--base", "HEAD", "-p", "build"))
    # one machine, seen by both TUs, changed once
    assert machine["reactions"]["removed"] == [reaction("Opened", "EvClose", ["Closed"])]
    assert machine["reactions"]["added"] == [reaction("Opened", "EvOpen", ["Closed"])]
    assert machine["findings"] == {"new": [], "fixed": []}


def test_a_change_in_a_namespace(repo, capsys):
    spaced = DOOR.replace("struct EvOpen", "namespace house {\nstruct EvOpen") + "}  // namespace house\n"
    commit(repo, {"door.cpp": spaced})
    write(repo, {"door.cpp": spaced.replace("sc::transition< EvClose, Closed >", "sc::transition< EvClose, Opened >")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["name"] == "house::Door"
    assert machine["reactions"]["removed"] == [reaction("house::Opened", "house::EvClose", ["house::Closed"])]
    assert machine["reactions"]["added"] == [reaction("house::Opened", "house::EvClose", ["house::Opened"])]


def test_a_revision_where_a_translation_unit_fails_to_parse(repo, capsys):
    broken = commit(repo, {"door.cpp": DOOR.replace("struct Closed;", "struct Closed : {")}, "broken")
    write(repo, {"door.cpp": DOOR})
    code, out, err = diff(capsys, "--base", broken[:10])
    assert (code, out) == (2, "")
    lines = err.splitlines()
    assert re.match(rf"sclint: error: base \({broken[:10]}\): door\.cpp:\d+:\d+: clang error: ", lines[0])
    assert lines[-1] == f"sclint: error: base ({broken[:10]}): 1 file could not be analysed whole; no diff made"
    # the same revision as the head: said of the head
    fixed = commit(repo, {}, "fixed")
    code, out, err = diff(capsys, "--base", fixed, "--head", broken)
    assert code == 2 and err.splitlines()[-1].startswith(f"sclint: error: head ({broken}): 1 file")


def test_a_side_s_errors_are_said_at_their_lines_and_a_boost_header_s_at_the_line_of_yours(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    # a type nobody declared, and a custom reaction without its react(): an error in Boost's header
    broken = DOOR.replace(
        "struct Closed : sc::simple_state< Closed, Door > {",
        "struct Closed : sc::simple_state< Closed, Door > {\n  Ajar ajar;",
    )
    broken = broken.replace("sc::transition< EvClose, Closed >", "sc::custom_reaction< EvClose >")
    write(repo, {"door.cpp": broken + "void run() { Door door; door.initiate(); }\n"})
    code, out, err = diff(capsys, "--base", "HEAD")
    assert (code, out) == (2, "")
    lines = err.splitlines()
    at = broken.splitlines().index("  Ajar ajar;") + 1
    assert f"sclint: error: working tree: door.cpp:{at}:3: clang error: unknown type name 'Ajar'" in lines
    boost = [line for line in lines if "instantiated from here" in line]
    assert boost and all(re.match(r"sclint: error: working tree: door\.cpp:\d+:\d+: clang error: ", b) for b in boost)
    assert all("/usr/include/boost/" in b for b in boost)
    assert not any("../" in line for line in lines)
    assert lines[-1] == "sclint: error: working tree: 1 file could not be analysed whole; no diff made"


def test_a_diff_of_two_revisions_names_files_as_the_working_tree_s_does(repo, capsys):
    first = commit(repo, {"door.cpp": DOOR})
    second = commit(repo, {"door.cpp": DOOR.replace("Opened", "Ajar")})
    code, out, err = diff(capsys, "--base", first, "--head", second, "--format", "markdown")
    assert code == 0, err
    comments = [line.strip() for line in out.splitlines() if line.strip().startswith("%% machine")]
    assert comments and all(re.fullmatch(r"%% machine Door \(door\.cpp:\d+\)", c) for c in comments), comments


def test_two_revisions_with_head(repo, capsys):
    first = commit(repo, {"door.cpp": DOOR})
    second = commit(repo, {"door.cpp": DOOR.replace("Opened", "Ajar")})
    write(repo, {"door.cpp": None})  # the working tree is not looked at
    data = diff_json(capsys, "--base", first, "--head", second)
    assert (data["base"], data["head"]) == (first, second)
    assert only_machine(data)["states"]["renamed"] == [{"base": "Opened", "head": "Ajar"}]


def test_a_state_moved_into_a_composite_is_a_changed_state(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    nested = DOOR.replace(
        "struct Door : sc::state_machine< Door, Closed > {};",
        "struct Frame;\nstruct Door : sc::state_machine< Door, Frame > {};\n"
        "struct Frame : sc::simple_state< Frame, Door, Closed > {};",
    ).replace("sc::simple_state< Closed, Door >", "sc::simple_state< Closed, Frame >")
    write(repo, {"door.cpp": nested})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["initial"] == {"base": ["Closed"], "head": ["Frame"]}
    code, out, err = diff(capsys, "--base", "HEAD")
    assert out.splitlines()[1:5] == [
        "Door (changed)",
        "  ~ initial Closed -> Frame",
        "  + state Frame",
        "  ~ state Closed: parent Door -> Frame",
    ], err
    assert machine["states"]["added"] == ["Frame"]
    assert machine["states"]["changed"] == [{"name": "Closed", "parent": {"base": "Door", "head": "Frame"}}]


@pytest.mark.parametrize(
    "args, why",
    [
        (["--base", "no-such-branch"], "unknown revision 'no-such-branch'"),
        (["--base", "HEAD", "--head", "v9"], "unknown revision 'v9'"),
    ],
)
def test_an_unknown_revision(repo, capsys, args, why):
    commit(repo, {"door.cpp": DOOR})
    assert diff(capsys, *args) == (2, "", f"sclint: error: {why}\n")


def test_not_a_git_repository(tmp_path, monkeypatch, capsys):
    outside = tmp_path / "plain"
    outside.mkdir()
    monkeypatch.chdir(outside)
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))
    assert diff(capsys, "--base", "HEAD") == (2, "", f"sclint: error: {outside} is not in a git repository\n")


def test_the_checkout_leaves_the_repository_as_it_was(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    write(repo, {"door.cpp": DOOR.replace("Opened", "Ajar")})
    before = (git(repo, "status", "--porcelain"), git(repo, "worktree", "list"), git(repo, "stash", "list"))
    assert diff(capsys, "--base", "HEAD")[0] == 0
    assert (git(repo, "status", "--porcelain"), git(repo, "worktree", "list"), git(repo, "stash", "list")) == before


def test_the_cache_serves_a_tree_checked_out_elsewhere(tmp_path, monkeypatch):
    """A rooted cache: the same files below another root are the same TUs (their facts
    moved to the new root); a header that differs there invalidates its includers."""
    monkeypatch.chdir(tmp_path)
    cache = tmp_path / "cache"
    for name in ("one", "two", "three"):
        write(tmp_path / name, {"door.hpp": DOOR, "door.cpp": '#include "door.hpp"\n'})
    write(tmp_path / "three", {"door.hpp": DOOR.replace("Opened", "Ajar")})

    def model(name):
        root = str(tmp_path / name)
        return analyze(Request(paths=[root], cache_dir=cache, root=root, use_database=False))

    first = model("one")
    assert first.from_cache == []
    second = model("two")
    assert second.from_cache == ["two/door.cpp"]
    [door] = second.machines.values()
    assert door.location.file == "two/door.hpp"
    third = model("three")
    assert third.from_cache == []
    assert sorted(s.name for s in next(iter(third.machines.values())).states.values()) == ["Ajar", "Closed"]


def renamed_door(repo: Path) -> None:
    """Opened replaced by Ajar since the commit, which keeps shallow history (so it is no
    mere rename): a state and two transitions each way."""
    commit(repo, {"door.cpp": DOOR})
    ajar = "struct Ajar : sc::simple_state< Ajar, Door, boost::mpl::list<>, sc::has_shallow_history >"
    write(
        repo, {"door.cpp": DOOR.replace("Opened", "Ajar").replace("struct Ajar : sc::simple_state< Ajar, Door >", ajar)}
    )


def test_markdown_summarises_and_draws_each_changed_machine(repo, capsys, tmp_path):
    renamed_door(repo)
    write(repo, {"lamp.cpp": DOOR.replace("Door", "Lamp").replace("Ev", "Lamp")})
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "markdown")
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == "<!-- sclint-diff -->"  # what CI finds its comment by
    assert "| `Door` | changed | +1 -1 ~0 | +2 -2 ~0 | 0 new, 0 fixed |" in lines
    assert "| `Lamp` | added | +2 -0 ~0 | +2 -0 ~0 | 0 new, 0 fixed |" in lines
    blocks = mermaid_blocks(out)
    assert len(blocks) == 2
    door = blocks[0].splitlines()
    assert door[:6] == [*FRONT_MATTER.splitlines(), "stateDiagram-v2"]
    assert "    Closed --> Ajar : EvOpen (added)" in door
    assert "    Closed --> Opened : EvOpen (removed)" in door  # the lost state drawn, dashed by its class
    assert "    class Ajar added" in door and "    class Opened removed" in door
    assert "    class Closed,Opened added" in blocks[1].splitlines()  # a new machine: all of it added
    assert_mermaid_draws(blocks, tmp_path / "pictures")


def test_markdown_of_an_empty_diff(repo, capsys):
    commit(repo, {"door.cpp": DOOR})
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "markdown")
    assert (code, out.splitlines()[-1]) == (0, "No state machine changed."), err
    assert "```mermaid" not in out


def test_svg_through_real_dot_draws_added_green_and_removed_red_and_struck_through(repo, capsys, tmp_path):
    """Removed parts are red and bold, not dashed: dashed is an unreachable state's, and
    an unreachable added state was green and dashed beside a removed red and dashed one
    (issue 30, 6); a removed state's name is struck through."""
    renamed_door(repo)
    picture = tmp_path / "diff.svg"
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "svg", "-o", str(picture))
    assert (code, out) == (0, ""), err
    svg = ElementTree.parse(picture).getroot()
    groups = {g.get("id"): g for g in svg.iter(f"{SVG}g") if g.get("class") == "edge"}
    added = [g for key, g in groups.items() if key.endswith(".added")]
    removed = [g for key, g in groups.items() if key.endswith(".removed")]
    assert len(added) == len(removed) == 2  # the two transitions each way
    for group in added:
        assert {p.get("stroke") for p in group.iter(f"{SVG}path")} == {GREEN4}
    for group in removed:
        [path] = group.iter(f"{SVG}path")
        assert path.get("stroke") == "red" and not path.get("stroke-dasharray")
    states = {title(g): g for g in svg.iter(f"{SVG}g") if g.get("class") == "node" and not title(g).endswith(".label")}
    ajar = [s for name, s in states.items() if "Ajar" in name]
    opened = [s for name, s in states.items() if "Opened" in name]
    assert [shape.get("stroke") for shape in ajar[0].iter(f"{SVG}path")] == [GREEN4]
    [outline] = opened[0].iter(f"{SVG}path")
    assert outline.get("stroke") == "red" and not outline.get("stroke-dasharray")
    assert opened[0].find(f".//{SVG}text[@text-decoration='line-through']") is not None


SVG = "{http://www.w3.org/2000/svg}"
GREEN4 = "#008b00"  # Graphviz's green4


def title(group) -> str:
    found = group.find(f"{SVG}title")
    return found.text if found is not None else ""


def test_png_and_dot(repo, capsys, tmp_path):
    renamed_door(repo)
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "png", "-o", str(tmp_path / "diff.png"))
    assert code == 0, err
    assert (tmp_path / "diff.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "dot")
    assert code == 0, err
    assert out.startswith("digraph statechart {") and 'color="green4"' in out and 'color="red"' in out
    subprocess.run(["dot", "-Tsvg", "-o", os.devnull], input=out, text=True, check=True)


def test_flags_naming_the_checkout_move_with_it():
    from sclint.analyzer.cache import relocate_text

    assert relocate_text("-I/work/repo", "/work/repo", "/tmp/base") == "-I/tmp/base"
    assert relocate_text("-I/work/repo/include", "/work/repo", "/tmp/base") == "-I/tmp/base/include"
    assert relocate_text("-I/work/repository", "/work/repo", "/tmp/base") == "-I/work/repository"
    assert relocate_text("--sysroot=/work/repo/sys", "/work/repo", "/tmp/base") == "--sysroot=/tmp/base/sys"


#: A machine whose outer state Frame holds the door, with a deep history Frame's
#: reactions return to.
FRAMED = (
    HEADERS.replace(
        "#include <boost/mpl/list.hpp>", "#include <boost/mpl/list.hpp>\n#include <boost/statechart/deep_history.hpp>"
    )
    + """\
struct EvOpen : sc::event< EvOpen > {};
struct EvClose : sc::event< EvClose > {};
struct EvBack : sc::event< EvBack > {};
struct Frame;
struct Closed;
struct Opened;
struct Outside;
struct House : sc::state_machine< House, Frame > {};
struct Frame : sc::simple_state< Frame, House, Closed, sc::has_deep_history > {
  typedef sc::transition< EvBack, Outside > reactions;
};
struct Closed : sc::simple_state< Closed, Frame > {
  typedef sc::transition< EvOpen, Opened > reactions;
};
struct Opened : sc::simple_state< Opened, Frame > {
  typedef sc::transition< EvClose, Closed > reactions;
};
struct Outside : sc::simple_state< Outside, House > {
  typedef sc::transition< EvBack, sc::deep_history< Closed > > reactions;
};
"""
)


def test_a_removed_composite_is_drawn_with_its_states_and_history(repo, capsys, tmp_path):
    commit(repo, {"house.cpp": FRAMED})
    flat = HEADERS + (
        "struct EvBack : sc::event< EvBack > {};\nstruct Outside;\n"
        "struct House : sc::state_machine< House, Outside > {};\n"
        "struct Outside : sc::simple_state< Outside, House > {\n"
        "  typedef sc::transition< EvBack, Outside > reactions;\n};\n"
    )
    write(repo, {"house.cpp": flat})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert machine["states"]["removed"] == ["Closed", "Frame", "Opened"]
    assert machine["initial"] == {"base": ["Frame"], "head": ["Outside"]}
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "markdown")
    assert code == 0, err
    [block] = mermaid_blocks(out)
    assert '    state "Frame (removed)" as Frame {' in block.splitlines()
    assert "    class Closed,Opened removed" in block.splitlines()
    assert "    Outside --> Frame : EvBack (H*) (to Closed) (removed)" in block.splitlines()
    assert_mermaid_draws([block], tmp_path / "pictures")
    picture = tmp_path / "house.svg"
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "svg", "-o", str(picture))
    assert code == 0, err
    svg = ElementTree.parse(picture).getroot()
    frame = [g for g in svg.iter(f"{SVG}g") if g.get("class") == "cluster" and "Frame" in title(g)]
    assert frame and all(
        p.get("stroke") == "red" and not p.get("stroke-dasharray") for p in frame[0].iter(f"{SVG}path")
    )
    removed = [g for g in svg.iter(f"{SVG}g") if g.get("class") == "edge" and g.get("id", "").endswith(".removed")]
    assert len(removed) == 4  # Frame -> Outside, Closed <-> Opened, Outside -> Frame's history


def test_files_marked_export_ignore_are_in_the_base(repo, capsys):
    """git archive would leave them out, and the machine would look added."""
    commit(repo, {".gitattributes": "door.cpp export-ignore\n", "door.cpp": DOOR})
    write(repo, {"door.cpp": DOOR.replace("Opened", "Ajar")})
    machine = only_machine(diff_json(capsys, "--base", "HEAD"))
    assert (machine["change"], machine["states"]["renamed"]) == ("changed", [{"base": "Opened", "head": "Ajar"}])


def test_markdown_mermaid_blocks_render_with_the_real_mermaid(repo, capsys, tmp_path):
    renamed_door(repo)
    write(repo, {"lamp.cpp": DOOR.replace("Door", "Lamp").replace("Ev", "Lamp"), "house.cpp": FRAMED})
    git(repo, "add", "-A")
    git(repo, "commit", "-qm", "more")
    changes = {
        "door.cpp": DOOR.replace("Closed", "Shut"),
        "lamp.cpp": None,
        "house.cpp": FRAMED.replace("Opened", "Ajar"),
    }
    write(repo, changes)
    code, out, err = diff(capsys, "--base", "HEAD", "--format", "markdown")
    assert code == 0, err
    blocks = mermaid_blocks(out)
    assert len(blocks) == 3  # Door and House changed, Lamp removed
    assert_mermaid_draws(blocks, tmp_path / "pictures")
