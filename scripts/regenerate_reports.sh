#!/usr/bin/env bash
# Regenerates the checked-in reports of the bundled arms other than two_link (puma560 and the
# one-link arms) by running, for each report, the command its "How to regenerate" section records
# (its own gains). two_link's reports come from the demo (`cargo run --release`), which a test
# checks for freshness.
#
#   scripts/regenerate_reports.sh [ARMGEN_BINARY]     (default: target/release/armgen)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/armgen}
[ -x "$bin" ] || { echo "error: $bin is not an executable (build it: cargo build --release)" >&2; exit 2; }
for arm in puma560 rled_one_link rlfj_one_link; do
    for md in reports/out/"$arm"/*.md; do
        [ "$(basename "$md")" = index.md ] && continue
        # The one line after "## How to regenerate" and its ```sh fence.
        cmd=$(awk '/^## How to regenerate/{f=1; next} f && /^armgen report /{print; exit}' "$md")
        [ -n "$cmd" ] || { echo "error: $md records no regeneration command" >&2; exit 2; }
        echo "+ $cmd"
        start=$SECONDS
        # The recorded command is `armgen report …` with single-quoted gains: run it with the
        # binary given.
        eval "\"$bin\" ${cmd#armgen }"
        echo "  ($((SECONDS - start)) s)"
    done
done
