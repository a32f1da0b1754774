#!/usr/bin/env bash
# Builds swarm-hil/hil:dev (override with IMAGE=...): a static release `hil` in an image FROM
# scratch, for `hil sweep` shards on Kubernetes, Slurm with containers, or plain Docker.
# CARGO_TARGET_DIR is honoured (default: the workspace's target/).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
image="${IMAGE:-swarm-hil/hil:dev}"
target_dir="${CARGO_TARGET_DIR:-$repo/target}"
triple=x86_64-unknown-linux-gnu

cd "$repo"
# With an explicit --target, RUSTFLAGS reach only the target's crates, not build scripts.
RUSTFLAGS='-C target-feature=+crt-static' cargo build --release --locked --target "$triple" -p hil
bin="$target_dir/$triple/release/hil"
if readelf -l "$bin" | grep -q INTERP || readelf -d "$bin" | grep -q NEEDED; then
    echo "build-hil-image.sh: $bin is dynamically linked; FROM scratch needs a static one" >&2
    exit 1
fi
context="$(mktemp -d)"
trap 'rm -rf "$context"' EXIT
strip -o "$context/hil" "$bin"
chmod 0755 "$context/hil"
install -m 0644 "$here/passwd" "$context/passwd"
cp "$here/Dockerfile.hil" "$context/Dockerfile"
DOCKER_BUILDKIT=0 docker build --quiet --tag "$image" "$context" >/dev/null
echo "build-hil-image.sh: built $image ($(docker image inspect --format '{{.Size}}' "$image" | awk '{printf "%.1f MB", $1/1e6}'))"
