# Lint, then the README's test command on a fresh runner: the unit tests and the notebooks (nbval), as `.ci/run` does.
name: tests

on:
  push:
  pull_request:

jobs:
  pytest:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        python-version: ["3.11", "3.12"]
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python-version }}
          cache: pip
      - name: Lint (ruff, configured in pyproject.toml)
        run: pip install -e ".[lint]" && ruff check .
      - name: Install and test (README, Quick start, second line)
        run: pip install -e ".[test]" && pytest
