# The documentation site: `scripts/docs` builds it into build/site (mkdocs --strict: a broken
# link or a page missing from the navigation fails the build).
site_name: Perilune
site_description: Monte Carlo campaigns for spacecraft in low lunar orbits and the Earth-Moon system
docs_dir: docs
site_dir: build/site
use_directory_urls: false
strict: true
theme:
  name: material
  features:
    - navigation.sections
markdown_extensions:
  - tables
  - toc:
      permalink: true
nav:
  - Home: index.md
  - Guide:
      - A first campaign: guide/first-campaign.md
      - A dispersed lifetime study: guide/dispersed-lifetime.md
      - A lifetime map: guide/lifetime-map.md
      - Low-thrust maintenance: guide/low-thrust-maintenance.md
      - Impulsive station-keeping: guide/station-keeping.md
      - The three-body kinds: guide/three-body.md
      - Coverage: guide/coverage.md
      - Running on a cluster: guide/cluster.md
      - Choosing fidelity: guide/fidelity.md
      - Presets: guide/presets.md
  - Reference:
      - Campaign keys: reference/campaign-keys.md
      - Command line: reference/command-line.md
      - Results file: reference/results-file.md
  - Models and validation:
      - Campaigns: campaigns.md
      - Models: models.md
      - Maintenance: maintenance.md
      - Station-keeping: station-keeping.md
      - Three-body problem: cr3bp.md
      - Frozen orbits: frozen-orbits.md
      - Coverage: coverage.md
      - Validation: validation.md
      - Performance: performance.md
      - Architecture: architecture.md
