#!/usr/bin/env bash
# The cores (avoidance and ORCA, wire, fusion, plant model, payload core, GCS timeline, judge) and the
# pure libraries under the drivers (scenario, models, MCAP format, plots, campaigns) must not be
# able to reach IO: no socket, shared-memory, signal, thread-pool, async or argument-parsing
# crate may appear among their normal dependencies. The drivers (`payload`, `gcs`, the crates
# of `hil`'s jobs) own those. Fails with the package and the path to the offending crate.
set -euo pipefail
cd "$(dirname "$0")/.."

cores=(avoid orca proto mesh world payload-core gcs-core judge scenario models record plots sweep)
forbidden='^(net|link|clap|signal-hook|nix|socket2|iceoryx2|tokio|mio|rayon|crossbeam-channel|tracing-subscriber)$'

status=0
for core in "${cores[@]}"; do
    found=$(cargo tree --locked -p "$core" -e normal --prefix none --format '{p}' \
        | sed 's/ v[0-9].*//' | sort -u | grep -E "$forbidden" || true)
    for crate in $found; do
        echo "core-purity: $core reaches $crate:" >&2
        cargo tree --locked -p "$core" -e normal -i "$crate" >&2
        status=1
    done
done
[ "$status" -eq 0 ] && echo "core-purity: ${cores[*]}: no IO crate among their dependencies"
exit "$status"
