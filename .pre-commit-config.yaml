# pre-commit install   (then every commit runs these; `pre-commit run --all-files` runs them once)
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff
        args: [--no-fix]
  - repo: local
    hooks:
      - id: mypy
        name: mypy
        # the project's own environment (numpy, scipy, yaml stubs): mypy reads [tool.mypy]
        entry: mypy
        language: system
        types: [python]
        pass_filenames: false
