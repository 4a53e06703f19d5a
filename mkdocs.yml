# The documentation site: `mkdocs build --strict` writes site/ (static: open site/index.html), `mkdocs serve` to edit
site_name: bubblerep
site_description: Reproduction of "Position control of an acoustic cavitation bubble by reinforcement learning"
docs_dir: docs
site_dir: site
use_directory_urls: false  # the built site opens from the file system, no server needed
theme:
  name: material
  features: [navigation.sections, navigation.top, content.code.copy, search.highlight]
  palette: {scheme: default, primary: indigo}
  font: false  # the system's fonts: no web fonts fetched, the site reads the same offline
# offline: search works from file:// (the index inlined); its iframe-worker shim and KaTeX are vendored from
# npm (docs/assets/vendor/update.sh), so nothing is fetched from a CDN
plugins: [search, offline]
hooks: [docs/hooks/relative_404.py]  # the 404 page's links relative, as the other pages'
extra:
  polyfills: [assets/vendor/iframe-worker/shim.js]
extra_javascript:
  - assets/javascripts/katex.js
  - assets/vendor/katex/katex.min.js
  - assets/vendor/katex/contrib/auto-render.min.js
extra_css:
  - assets/vendor/katex/katex.min.css
  - assets/stylesheets/extra.css
markdown_extensions:
  - tables
  - toc: {permalink: true}
  - admonition
  - pymdownx.superfences
  - pymdownx.arithmatex: {generic: true}
# committed study files, and the generated table fragments that a page embeds (each shown there, not alone)
exclude_docs: |
  hooks/
  sweep/seeds/
  universal/study/
  stage_times/
  assets/vendor/package*.json
  assets/vendor/update.sh
  cluster/*.log
  /claims.md
  /stage_times.md
  paper_run_xeon/stage_times.md
  sweep/summary.md
  sweep/statistics/statistics.md
  evaluate/controllers.md
  robustness/summary.md
  velocity_maps/summary.md
  universal/radius_study.md
  ablation/summary.md
  ablation/terminal_reward/summary.md
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The pipeline and its configs: pipeline.md
  - Cluster and GPU:
      - cluster-gpu.md
      - A real cluster run: cluster/quick_sweep.md
  - The model: model.md
  - Simulation and solvers: solvers.md
  - Chaos and reproducibility: chaos.md
  - "The control problem: env and DDPG": control.md
  - Making the agent learn: learning.md
  - Results:
      - "Linear theory and bifurcation (Figs. 1-2)": results/physics.md
      - Training sweep: results/sweep.md
      - Sweep on many seeds: results/sweep-statistics.md
      - Evaluation: results/evaluation.md
      - Velocity maps: results/velocity-maps.md
      - Robust control: results/robustness.md
      - Universal control: results/universal.md
      - "Agents study (the plan, its results)": results/agents.md
      - Two coupled bubbles: results/two-bubbles.md
      - Claims: results/claims.md
      - The paper run and stage times: results/paper-run.md
      - Benchmarks: results/benchmarks.md
  - Reference:
      - "The environment: specification": reference/environment.md
      - "The two-bubble environment": reference/two-bubble-environment.md
      - Configuration: reference/configuration.md
      - Command line: reference/cli.md
  - Development: development.md
  - Contributing: contributing.md
  - Changelog: changelog.md
