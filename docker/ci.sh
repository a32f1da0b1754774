#!/usr/bin/env bash
# CI's proof of job 2 with a swarm of boards (needs Docker, docker-compose and root):
#   1. the crossing patrol with all eight UAVs on boards, 20 % loss carried out on every board's
#      radio link (an nftables rule on the link drops the air's copies at random) and UAV 113's
#      two-second outage as a real cut of its radio link (ip link down): the recording shows
#      the copies sent into the cut link only then, the plant's counters one cut;
#   2. nothing is left: no container, network, bridge or nftables table of the bench.
# The run must PASS. One run proves both faults: a second swarm run would add minutes to CI.
# OUT (default out/ci-boards) keeps the run's folder.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$(realpath -m "${OUT:-$here/../out/ci-boards}")"
project=swarm-hil-ci
say() { echo "docker/ci.sh: $*"; }

leftovers() {
    local left=""
    left+="$(docker ps -aq --filter "label=com.docker.compose.project=$project")"
    left+="$(docker network ls -q --filter "label=com.docker.compose.project=$project")"
    for bridge in shil-lan shil-radio; do # swarm.sh's default bridge names
        ip link show "$bridge" >/dev/null 2>&1 && left+=" bridge $bridge"
    done
    left+="$(nft list tables 2>/dev/null | grep swarm_hil_ || true)"
    echo "$left"
}

"$here/build.sh"
[[ -z "$(leftovers)" ]] || { say "leftovers of an earlier bench before the start: $(leftovers)"; exit 1; }

say "the crossing patrol, 8 boards, 20 % loss on every radio link (nftables), UAV 113 cut 100-102 s (ip link down)"
PROJECT=$project SCENARIO="$here/scenarios/crossing-patrol-link-faults.toml" OUT="$out/patrol" \
    "$here/swarm.sh"
# The copies sent into a cut link: to UAV 113 only, and only in its outage [100, 102).
python3 "$here/link_windows.py" "$out/patrol/run.mcap" --expect-links 8 --expect-cut 113:100:102 \
    --counters "$out/patrol/counters/plant.json" --expect-loss 0.2

left="$(leftovers)"
[[ -z "$left" ]] || { say "left behind: $left"; exit 1; }
say "the board run passed; no container, network, bridge or nftables table left"
