# The documentation site: `python -m pip install ".[docs]" && mkdocs build --strict`
# (.ci/run builds it with warnings as errors). The pages are docs/*.md; every code block in
# them runs in the test suite (tests/test_docs.py). A page that is not in `nav` below is
# added to its section by docs/site_hooks/nav.py, so a new guide is never unreachable.
site_name: premo
site_description: Guaranteed precision analysis and design of microrobots
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
  navigation_depth: 3
exclude_docs: |
  *.py
  site_hooks/
  __pycache__/
hooks:
  - docs/site_hooks/nav.py
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_submodules: false
            members_order: source
            filters: ["!^_"]
            heading_level: 2
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
nav:
  - Home: index.md
  - User guide:
      - Model files: guide-models.md
      - URDF and precision maps: guide-urdf-and-maps.md
      - Precision analysis: guide-analysis.md
      - Reports and notebooks: guide-reports.md
      - Precision design: guide-design.md
      - Tasks: task-format.md
      - Calibration: guide-calibration.md
      - Laser-driven micro-agents: guide-agents.md
      - "Micro-agents: readings and robustness": guide-agent-readings.md
      - "Micro-agents: control and courses": guide-agent-control.md
      - "Micro-agents: magnetic and vibration drives": guide-drives.md
      - Thermal micro-actuators: guide-actuators.md
      - The interval core: guide-interval.md
  - Reference:
      - Model file format: model-format.md
      - Agent file format: agent-format.md
      - Actuator netlist format: actuator-format.md
      - How the guarantee is obtained: guarantee.md
  - Development: development.md
  - API:
      - premo: api/premo.md
      - premo.interval: api/interval.md
      - premo.kinematics: api/kinematics.md
      - premo.analysis: api/analysis.md
      - premo.design: api/design.md
      - premo.microagent: api/microagent.md
      - premo.actuator: api/actuator.md
      - premo.viz: api/viz.md
      - units, YAML, errors: api/foundation.md
