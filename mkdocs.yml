site_name: rvcomp
site_description: Re-entry vehicle dispersion from entry angular misalignment — simulation, theory, verification and targeting compensation
repo_url: ""
strict: true
hooks:
  - docs/_hooks/sphinx_roles.py
exclude_docs: |
  _hooks/
  snippets/
theme:
  name: material
  # The system fonts: the default fetches Roboto from a font CDN at view time.
  font: false
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The physics: physics.md
  - Frames and sign conventions: frames.md
  - How-to:
      - Write a case file: howto/case-files.md
      - Simulate: howto/simulate.md
      - Compensate a misalignment: howto/compensate.md
      - Target on a rotating Earth: howto/rotating-earth.md
      - Build a targeting correction table: howto/correction-table.md
      - Run a Monte Carlo (and on Dask): howto/montecarlo.md
      - Sweep parameters, trade the roll rate: howto/studies.md
      - Reproduce the paper: howto/paper.md
      - Verify the derivations: howto/verify.md
  - Examples: examples.md
  - The verification report: verification.md
  - Benchmarks: benchmarks.md
  - API reference:
      - Cases and vehicles: api/case.md
      - Study fields: api/fields.md
      - Atmosphere: api/atmosphere.md
      - The models (CasADi): api/dynamics.md
      - Simulation: api/simulation.md
      - Theory: api/theory.md
      - Derivations: api/derivations.md
      - The paper reproduced: api/paper.md
      - Trajectory to impact: api/trajectory.md
      - Targeting compensation: api/targeting.md
      - Studies and statistics: api/studies.md
      - Trim asymmetry and the roll-rate trade: api/trade.md
      - Plotting: api/plotting.md
      - Errors, units, files and caches: api/support.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  # $...$ and $$...$$ in the pages, rendered in the browser by the KaTeX served from
  # docs/javascripts/katex/ (no CDN; see its SOURCE.txt).
  - pymdownx.arithmatex:
      generic: true
extra_javascript:
  - javascripts/katex/katex.min.js
  - javascripts/katex/contrib/auto-render.min.js
  - javascripts/katex-init.js
extra_css:
  - javascripts/katex/katex.min.css
validation:
  anchors: warn
