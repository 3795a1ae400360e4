# conda alternative to `python -m pip install -e ".[course,dev]"`: the package list lives in
# pyproject.toml only; conda provides Python and pip installs the rest from it.
name: ddg-course
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e .[course,dev]
