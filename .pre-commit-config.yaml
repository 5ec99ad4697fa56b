# The checks of `make lint` and `make typecheck` on each commit to sclint itself
# (CONTRIBUTING.md): `.venv/bin/pre-commit install` once in a clone.  The hooks users
# run on their own code are another file, .pre-commit-hooks.yaml.
#
# Local hooks, so that nothing is fetched but PyPI packages: pre-commit makes each hook
# an environment of the versions pyproject.toml pins (tests/unit/test_precommit_config.py
# holds them equal), and tests/integration/test_precommit.py runs them on a clean clone.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: python
        types_or: [python, pyi]
        additional_dependencies: [ruff==0.17.5]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude
        language: python
        types_or: [python, pyi]
        additional_dependencies: [ruff==0.17.5]
      # the whole package, as `make typecheck` checks it ([tool.mypy] in pyproject.toml):
      # a change in one module can break another's types.  sclint's own dependencies
      # are there for their annotations (libclang's bindings have none).
      - id: mypy
        name: mypy
        entry: mypy
        language: python
        files: ^(sclint/.*\.py|pyproject\.toml)$
        pass_filenames: false
        additional_dependencies:
          - mypy==2.5.0
          - types-networkx==3.6.1.20261204
          - tomli==2.5.0
          - pygls==2.1.1
          - rich==15.0.0
