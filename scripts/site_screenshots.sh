#!/usr/bin/env bash
# Screenshots of the built manual in a real headless browser: its home page and one
# reference page (the experiment keys), written to docs/images/site-*.png.
#
#   scripts/site_screenshots.sh            (builds the site into a temporary folder first)
#
# Needs chromium (Debian: apt-get install chromium) and the project's environment with the
# dev extras (mkdocs). Installs nothing; starts no server (the pages are read as files).
set -euo pipefail
cd "$(dirname "$0")/.."

MKDOCS=${MKDOCS:-.venv/bin/mkdocs}
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
[ -n "$CHROMIUM" ] || { echo "site_screenshots.sh: no chromium: apt-get install chromium" >&2; exit 1; }
[ -x "$MKDOCS" ] || MKDOCS=$(command -v mkdocs) || { echo "site_screenshots.sh: no mkdocs: pip install -e '.[dev]'" >&2; exit 1; }

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
NO_MKDOCS_2_WARNING=1 DISABLE_MKDOCS_2_WARNING=true "$MKDOCS" build --strict --quiet -d "$WORK/site"

shot() {  # shot PAGE.html OUT.png
  "$CHROMIUM" --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$WORK/profile" \
    --window-size=1280,900 --screenshot="$2" "file://$WORK/site/$1" 2>/dev/null
  echo "$2"
}
shot index.html docs/images/site-home.png
shot reference/keys.html docs/images/site-reference-keys.png
