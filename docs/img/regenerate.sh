#!/usr/bin/env bash
# Regenerates the chart's pictures in docs/img from the default design (embedded data,
# seed 1), the chart the README's `design` writes, and records the id of the chart they
# show in docs/img/shown.txt: tests/readme.rs checks that id against the chart the
# README's `design` makes, so a picture of another chart is caught.
# Needs poppler-utils (pdftoppm, pdftotext). Run from anywhere: docs/img/regenerate.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
out=out/docs-img
cargo run --release --quiet -- design --out "$out" --quiet >/dev/null
pdf="$out/rigging-chart.pdf"
pages=$(pdfinfo "$pdf" | awk '/^Pages:/ {print $2}')
# The first page whose text begins with `heading` (the running header aside).
page_of() {
  for ((p = 1; p <= pages; p++)); do
    if pdftotext -f "$p" -l "$p" -layout "$pdf" - | sed -n '2,6p' | grep -q "^$1"; then
      echo "$p"
      return
    fi
  done
  echo "no page begins with '$1'" >&2
  exit 1
}
shot() { # page, dpi, name
  pdftoppm -png -r "$2" -f "$1" -l "$1" -singlefile "$pdf" "docs/img/$3"
}
shot 1 80 title-page
shot 2 80 chart-page
shot "$(page_of 'Design$')" 80 design-page
shot "$(page_of 'Exceedance against mass')" 60 chart-exceedance
id=$(sed -n 's/.*"chart_id": *"\([0-9a-f]*\)".*/\1/p' "$out/validation.json" | head -1)
printf '%s\n' "$id" > docs/img/shown.txt
echo "docs/img: title-page, chart-page, design-page, chart-exceedance of chart $id"
