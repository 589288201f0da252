# The documentation site: `pip install ".[docs]" && mkdocs build --strict` from the repository root
# writes it into site/. The getting-started, method and guide pages include the README's sections
# (pymdownx.snippets, between its `--8<--` markers) and the case-file page cases/README.md, so each
# text has one source; docs/hooks/case_reference.py fills the case-file reference from the schema.
site_name: slosh
site_description: A 2-D multiphase MPS solver for layered-liquid sloshing in moving tanks
docs_dir: docs
site_dir: site
exclude_docs: |
  hooks/

nav:
  - Getting started: index.md
  - Guide: guide.md
  - Case files:
      - Case files: cases.md
      - Case-file reference: case-reference.md
  - Theory and method:
      - The method: method.md
      - Theory and reference data: theory.md
  - Validation and benchmarks:
      - Validation: validation.md
      - The paper's cases: paper.md
      - Stabilisation: stabilisation.md
      - Loads: loads.md
      - Benchmarks: benchmarks.md
  - API reference: api.md

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

hooks:
  - docs/hooks/case_reference.py

markdown_extensions:
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            show_source: false
            show_root_heading: true
            heading_level: 3
            members_order: source
            docstring_style: google
            # the source and _core.pyi only, never the compiled module, whose docstrings are shorter than
            # the stub's (which give the units): the same pages with or without a core built into python/
            allow_inspection: false
            show_signature_annotations: true
            separate_signature: true
