site_name: uwl — using-while-learning control
site_description: A controller that learns online from sparse evaluative feedback and is usable from its first step.
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
hooks:
  # Adds the notebooks of examples/ to the site, so they live in one place.
  - docs/hooks/notebooks.py
exclude_docs: |
  hooks/
  *.json
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
plugins:
  - search
  - mkdocs-jupyter:
      include: ["examples/*.ipynb"]
      # Notebooks are stored without outputs; the build executes each one, and a cell that
      # raises fails the build.
      execute: !ENV [UWL_DOCS_EXECUTE, true]
      allow_errors: false
      include_source: true
      # no cache: every build runs the notebooks against the code as it is now
      cache: false
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            docstring_options:
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2
nav:
  - Home: index.md
  - Tutorials:
      - Quickstart: tutorials/quickstart.md
      - Your own plant, your own loop: tutorial.md
      - Teaching by clicks: tutorials/clicks.md
      - Teach the robot yourself: teaching.md
      - Plants from models, LQR as the reference: tutorials/models.md
      - Pole balancing: tutorials/pole-balancing.md
      - Plants with dynamics, rewards with foresight: tutorials/dynamic-plants.md
      - Gymnasium and stable-baselines3: tutorials/gymnasium.md
      - Reproducing the thesis: tutorials/reproducing.md
      - Saving and resuming a learner: tutorials/checkpoints.md
  - Notebooks:
      - Quickstart: examples/quickstart.ipynb
      - Your own plant: examples/own_plant.ipynb
      - Teaching by clicks: examples/clicks.ipynb
      - A model-based plant and LQR: examples/model_lqr.ipynb
      - Gymnasium and SB3: examples/gymnasium_sb3.ipynb
  - Concepts:
      - The method: concepts/method.md
      - Parts and recipes: concepts/parts.md
      - Measurements and figures: concepts/measurements.md
      - Speed: concepts/speed.md
      - Choices where the thesis is silent: choices.md
      - Measurements behind the choices:
          - measurements/index.md
          - The faithful method: measurements/faithful.md
          - Steps and probes: measurements/steps-and-probes.md
          - Small initial output weights: measurements/initial-weights.md
          - Hindsight on every seed: measurements/hindsight.md
          - Walls, holds, a target limit: measurements/walls-holds-limits.md
          - Probe waits: measurements/probe-waits.md
          - Hindsight and System A: measurements/hindsight-and-system-a.md
          - The single walk: measurements/single-walk.md
          - uwl's default takes hindsight: measurements/default-hindsight.md
          - The advantage rule's ceiling: measurements/advantage-ceiling.md
          - Clicks from people: measurements/people.md
          - Following a walker: measurements/following.md
          - The emergency stop: measurements/emergency-stop.md
          - The belief and the anchor: measurements/goal-anchor.md
      - Social positioning: social-positioning.md
  - Results:
      - Summary: results.md
      - Reproducing the thesis: reproduction.md
      - Every seed, every preference: every-seed.md
      - Comparison with RL baselines: comparison.md
      - Pole balancing and model plants: pole-balancing.md
      - Set points on second-order plants: set-points.md
      - Following a person on the Pioneer robot: following.md
      - Passing a person in a corridor: passing.md
      - Taught by simulated people: teachers.md
      - Reliability under faults and bad input: reliability.md
  - API reference:
      - Core (uwl): api/core.md
      - Plants from models (uwl.models): api/models.md
      - Environments (uwl.envs): api/envs.md
      - Analysis (uwl.analysis): api/analysis.md
      - Baselines (uwl.baselines): api/baselines.md
      - Concrete plants (plants): api/plants.md
      - The command (uwl.cli): api/cli.md
      - The lab (lab/): api/lab.md
