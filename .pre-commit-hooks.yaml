# pre-commit hooks of sclint (https://pre-commit.com).  README.md, "Using sclint", shows
# the configuration to add to a repository's .pre-commit-config.yaml.

# The changed C and C++ files are passed.  With a compile database (build/,
# compile_commands.json; or args: [-p, DIR]) the model is built from all of its
# translation units and only findings in the passed files are reported, so splitting
# the file list over several calls cannot make whole-program rules misfire.
- id: sclint
  name: sclint
  description: Static analysis of Boost.Statechart state machines.
  # --tracked: a folder in args gives what is committed, not loose files beside it
  entry: sclint check --tracked
  language: python
  types_or: [c++, c]
  # one process analyses the whole database (cached); parallel calls would repeat it
  require_serial: true
  # the oldest pre-commit that knows types_or
  minimum_pre_commit_version: "2.9.0"

# Keeps committed diagrams current: fails, naming the file, when a diagram on disk
# differs from what `sclint diagram` would write.  No file names are passed: the inputs
# and the diagram file are the hook's args, e.g. args: [src/, -o, docs/machine.mmd].
- id: sclint-diagram
  name: sclint diagram
  description: Check that committed state machine diagrams match the code.
  entry: sclint diagram --check --tracked
  language: python
  pass_filenames: false
  # on every commit, not only those changing C or C++ files: a diagram file that is
  # deleted, or configured and not yet written, must fail the hook, not skip it
  always_run: true
  require_serial: true
  minimum_pre_commit_version: "2.9.0"
