#!/usr/bin/env python3
"""What a recording says of the boards' real radio links: the copies the air handed to each
board's link (`ToLink`), and the windows in which that link was cut (`ToLink {cut: true}`: the
plant had set it down for an outage).

Usage: link_windows.py RUN.mcap [--expect-cut UAV:FROM:TO ... | --expect-no-cut] [--expect-links N]
                       [--counters PLANT.json [--expect-loss P]]

Prints one JSON object: {"to_link": {uav: copies}, "cut": {uav: [[first_s, last_s], ...]}}.
With --expect-cut, exits 1 unless each named UAV's cut copies all lie in [FROM, TO) and some do,
and no other UAV has any; with --expect-no-cut, unless no link was cut; with --expect-links, unless at least N UAVs received copies through a
real link. The copies the recording marks are what the air decided; what the links did is in the
plant's counters: with --counters (OUT/counters/plant.json) it also exits 1 if a link change
failed, if the links were not cut exactly once per expected outage (and never otherwise), if the
air heard a UAV while its link was cut (its heartbeats cannot cross a cut link), or, with
--expect-loss, if a board's link did not drop its share of the copies (within 5 standard errors).
"""
import argparse
import json
import sys

try:
    from mcap.reader import make_reader
except ImportError:
    print("python mcap module missing: pip install mcap", file=sys.stderr)
    sys.exit(3)

# Copies cut at instants farther apart than this belong to different windows (heartbeats come
# at 1 Hz or faster, so one window's copies are at most a period apart).
GAP_S = 1.5


def read(path):
    to_link = {}
    cut_times = {}
    heard = {}
    with open(path, "rb") as f:
        for _, _, message in make_reader(f).iter_messages(topics=["/air/delivery"]):
            report = json.loads(message.data)
            heard.setdefault(report["from"], []).append(report["t_s"])
            outcome = report["outcome"]
            if not isinstance(outcome, dict) or "ToLink" not in outcome:
                continue
            to = report["to"]
            to_link[to] = to_link.get(to, 0) + 1
            if outcome["ToLink"]["cut"]:
                cut_times.setdefault(to, []).append(report["t_s"])
    cut = {}
    for uav, times in cut_times.items():
        windows = []
        for t in sorted(times):
            if windows and t - windows[-1][1] <= GAP_S:
                windows[-1][1] = t
            else:
                windows.append([t, t])
        cut[uav] = windows
    cut_copies = {uav: len(times) for uav, times in cut_times.items()}
    return to_link, cut, heard, cut_copies


def check_counters(args, to_link, heard, expected, cut_copies):
    """What the plant's counters say the links did."""
    links = json.load(open(args.counters))["real_links"]
    problems = []
    if links["failures"]:
        problems.append(f"{links['failures']} link change(s) failed (see the plant's log)")
    for uav, n in links["cuts"].items():
        want = 1 if int(uav) in expected else 0
        if n != want:
            problems.append(f"UAV {uav}'s link was cut {n} time(s), expected {want}")
    for uav, (lo, hi) in expected.items():
        # Well inside the window: the cut is made at the step the window starts.
        inside = [t for t in heard.get(uav, []) if lo + 0.5 <= t < hi - 0.05]
        if inside:
            problems.append(f"the air heard UAV {uav} at {inside[:3]} while its link was cut")
    if args.expect_loss is not None:
        p = args.expect_loss
        for uav, sent in to_link.items():
            # A copy sent into a cut link never reaches the loss rule: not in its share.
            n = sent - cut_copies.get(uav, 0)
            lost = links["lost_on_link"].get(str(uav), 0)
            share = lost / n
            bound = 5 * (p * (1 - p) / n) ** 0.5 + 0.01
            if abs(share - p) > bound:
                problems.append(f"UAV {uav}'s link dropped {lost} of {n} copies ({share:.3f}), expected {p} ± {bound:.3f}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("mcap")
    parser.add_argument("--expect-cut", action="append", default=[], metavar="UAV:FROM:TO")
    parser.add_argument("--expect-no-cut", action="store_true")
    parser.add_argument("--expect-links", type=int, default=0, metavar="N")
    parser.add_argument("--counters", metavar="PLANT.json")
    parser.add_argument("--expect-loss", type=float, metavar="P")
    args = parser.parse_args()
    to_link, cut, heard, cut_copies = read(args.mcap)
    print(json.dumps({"to_link": to_link, "cut": cut}, sort_keys=True))
    problems = []
    if len(to_link) < args.expect_links:
        problems.append(f"{len(to_link)} UAVs got copies through a real link, expected {args.expect_links}")
    expected = {}
    for spec in args.expect_cut:
        uav, lo, hi = spec.split(":")
        expected[int(uav)] = (float(lo), float(hi))
    if args.expect_cut or args.expect_no_cut:
        for uav, windows in cut.items():
            if uav not in expected:
                problems.append(f"UAV {uav}'s link was cut at {windows}, but it has no outage")
        for uav, (lo, hi) in expected.items():
            windows = cut.get(uav, [])
            if not windows:
                problems.append(f"UAV {uav}: no copy went into a cut link in [{lo}, {hi})")
            elif windows[0][0] < lo or windows[-1][1] >= hi:
                problems.append(f"UAV {uav}: cut at {windows}, outside its outage [{lo}, {hi})")
    if args.counters:
        problems += check_counters(args, to_link, heard, expected, cut_copies)
    for p in problems:
        print(f"link_windows: {p}", file=sys.stderr)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
