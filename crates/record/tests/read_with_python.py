#!/usr/bin/env python3
"""Read an MCAP file with the official `mcap` Python reader and print per-topic counts as JSON.

Usage: read_with_python.py FILE.mcap

Prints {"counts": {topic: n}, "summary_counts": {topic: n} or null, "json_ok": n,
"json_bad": n}. Every message on a `json` channel is decoded with json.loads; a failure is
counted in json_bad. Exit status 3 if the `mcap` module is missing (pip install mcap).
"""
import json
import sys

try:
    from mcap.reader import make_reader
except ImportError:
    print("python mcap module missing: pip install mcap", file=sys.stderr)
    sys.exit(3)


def main(path):
    counts = {}
    json_ok = 0
    json_bad = 0
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        summary_counts = None
        if summary is not None and summary.statistics is not None:
            summary_counts = {}
            for channel_id, n in summary.statistics.channel_message_counts.items():
                topic = summary.channels[channel_id].topic
                summary_counts[topic] = summary_counts.get(topic, 0) + n
        for schema, channel, message in reader.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.message_encoding == "json":
                try:
                    json.loads(message.data)
                    json_ok += 1
                except ValueError:
                    json_bad += 1
    print(json.dumps({"counts": counts, "summary_counts": summary_counts,
                      "json_ok": json_ok, "json_bad": json_bad}, sort_keys=True))


if __name__ == "__main__":
    main(sys.argv[1])
