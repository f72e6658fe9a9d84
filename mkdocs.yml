# The user's manual: `make docs` builds it into site/ (offline, warnings are errors).
# Reference pages are generated at build time by scripts/gen_docs.py (mkdocs-gen-files);
# the Python API from docstrings by mkdocstrings.
site_name: swarm_mj
site_description: Morphogenetic Engineering in a flock of wheeled robots, simulated in MuJoCo
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false

theme:
  name: material
  font: false          # no web fonts: the site builds and reads offline
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
  palette:
    - scheme: default
      toggle: {icon: material/brightness-7, name: dark theme}
    - scheme: slate
      toggle: {icon: material/brightness-4, name: light theme}

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - tables
  - admonition
  - attr_list
  - md_in_html
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.details

hooks:
  - scripts/docs_hooks.py   # Sphinx roles in docstrings shown as plain code

plugins:
  - search
  - gen-files:
      scripts: [scripts/gen_docs.py]
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]

nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - How-to guides:
      - Write a genome: how-to/genome.md
      - Write and run a sweep: how-to/sweeps.md
      - Faults and repair: how-to/faults.md
      - Grow large structures: how-to/large-structures.md
      - Travel and push a box: how-to/locomotion.md
      - Look at a run: how-to/viewing.md
      - Regression tests on fixed seeds: how-to/regression-tests.md
      - Bring your own controller: controllers.md
      - Tune and calibrate: tuning.md
      - Learning environments: envs.md
  - The model: model.md
  - Results:
      - results/index.md
      - Paper scenarios: results/paper.md
      - Campaigns: campaigns.md
      - Resilience: resilience.md
      - Scaling and settling: settling.md
      - Morphologies: results/morphologies.md
      - Locomotion: locomotion.md
      - Performance: performance.md
  - Reference:
      - Experiment keys: reference/keys.md
      - Experiment files: experiments.md
      - Command line: reference/cli.md
      - Result fields: reference/metrics.md
      - Genome grammar: reference/genome.md
      - Python API:
          - reference/api/index.md
          - Config: reference/api/config.md
          - Running trials: reference/api/sim.md
          - Controller interface: reference/api/controller.md
          - Growth: reference/api/growth.md
          - Campaigns: reference/api/campaign.md
          - Python API, plugins, environments: reference/api/python.md
  - Background:
      - Genomes and growth: genome.md
      - Robots, arena, physics: world.md
      - Observers: observe.md
  - Troubleshooting: troubleshooting.md
  - Changelog: changelog.md
