#!/usr/bin/env bash
# Shows that shards on separate machines give exactly one local run's report: the first RUNS
# runs of a campaign as SHARDS containers of the FROM-scratch hil image (no network, each with
# JOB_COMPLETION_INDEX set as a Kubernetes Indexed Job would), merged on the host, compared byte
# for byte with the same runs done by one local `hil sweep`. Leaves no container behind.
#
#   deploy/sharded-docker.sh                 # CAMPAIGN=random-encounters RUNS=24 SHARDS=3
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
campaign="${CAMPAIGN:-random-encounters}"
runs="${RUNS:-24}"
shards="${SHARDS:-3}"
image="${IMAGE:-swarm-hil/hil:dev}"
target_dir="${CARGO_TARGET_DIR:-$repo/target}"
work="$(mktemp -d)"
names=()
cleanup() {
    for n in "${names[@]}"; do docker rm -f "$n" >/dev/null 2>&1 || true; done
    rm -rf "$work"
}
trap cleanup EXIT

IMAGE="$image" "$here/build-hil-image.sh"
hil="$target_dir/x86_64-unknown-linux-gnu/release/hil"
chmod 0777 "$work"

echo "sharded-docker.sh: $runs runs of $campaign as $shards containers"
for i in $(seq 0 $((shards - 1))); do
    name="hil-sweep-shard-$i-$$"
    names+=("$name")
    docker run -d --name "$name" --network none -e JOB_COMPLETION_INDEX="$i" \
        -v "$work:/results" "$image" \
        sweep "$campaign" --runs "$runs" --shards "$shards" --jobs 1 --out "/results/shard-{shard}" >/dev/null
done
for n in "${names[@]}"; do
    code="$(docker wait "$n")"
    if [[ "$code" != 0 ]]; then
        docker logs "$n" >&2
        echo "sharded-docker.sh: $n exited $code" >&2
        exit 1
    fi
done
shard_dirs=()
for i in $(seq 0 $((shards - 1))); do shard_dirs+=("$work/shard-$i"); done
"$hil" sweep merge "${shard_dirs[@]}" --out "$work/merged"
"$hil" sweep "$campaign" --runs "$runs" --out "$work/local" >/dev/null
for f in runs.jsonl report.json report.md; do
    if ! cmp -s "$work/merged/$f" "$work/local/$f"; then
        echo "sharded-docker.sh: $f of the merged shards differs from the local run" >&2
        diff <(head -c 4000 "$work/merged/$f") <(head -c 4000 "$work/local/$f") >&2 || true
        exit 1
    fi
done
echo "sharded-docker.sh: $shards shards merged = one local run (runs.jsonl, report.json, report.md identical)"
sed -n '1,12p' "$work/merged/report.md"
