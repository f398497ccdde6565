# pre-commit install: runs ruff (lint and import order, config in pyproject.toml) on the files of each commit.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
