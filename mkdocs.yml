# The documentation site: docs/ built by Debian's mkdocs (1.4) into a static site, its front page
# the README. Build it with scripts/site (it stages README.md as the front page); the suite builds
# it with --strict and opens every page in headless Chromium (tests/scripts/site_check.py).
site_name: tumble
site_description: DEM of bead beds in a rotating, baffled, contact-heated drum; the analysis and pictures of their segregation
docs_dir: docs
use_directory_urls: false  # pages open from the folder itself (file://), no server needed
theme:
  name: mkdocs
  highlightjs: false  # the theme would fetch highlight.js from a CDN: the site reaches nothing outside itself
  locale: en
plugins: []  # no search: its index is fetched by script, which a page opened from disk may not do
nav:
  - Home: index.md
  - Programs:
      - tumble-sim: guides/tumble-sim.md
      - tumble-analyze: guides/tumble-analyze.md
      - tumble-render: guides/tumble-render.md
      - Python module: python.md
  - Cases:
      - Case files: guides/case-files.md
      - Case keys: case-keys.md
      - Heat variants: guides/heat-variants.md
      - Campaigns: guides/campaigns.md
      - MPI: guides/mpi.md
  - Files:
      - The log: guides/log.md
      - The file contract: guides/file-contract.md
  - Building: guides/building.md
  - Speed:
      - Speed: guides/speed.md
      - Where the time goes: performance.md
  - Inside:
      - Architecture: architecture.md
      - Notation: notation.md
  - Results:
      - Results: results.md
      - Results history: results-history.md
