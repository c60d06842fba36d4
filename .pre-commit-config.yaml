# pre-commit install   (after `make setup`): the same checks as `make lint`, from the
# venv's own tools, so the hook needs no download.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff (ruff.toml)
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: paramdocs
        name: generated parameter files are current (make params)
        entry: .venv/bin/python -m rmfc_ros.stack.paramdocs --check
        language: system
        pass_filenames: false
        files: ^(rmfc_ros|sim_node)/.*\.py$|^config/.*\.yaml$|^README\.md$
