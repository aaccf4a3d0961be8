#!/usr/bin/env python3
"""Independent reader of railride MCAP files (called by tests/mcap_roundtrip.rs).

Reads the file with the Python `mcap` package with CRC validation, validates every message
against its channel's JSON Schema with the `jsonschema` package, checks that `log_time` is
strictly increasing per channel and equals `publish_time` and `round(t_s * 1e9)`, optionally
checks the number of messages per sample topic and compares every value with a CSV trace of the
same run (the schema property's `title` names the CSV column). Prints one JSON document
(counts, metadata, attachments) on stdout for the Rust test to compare; exits 1 on any failure.

usage: read_mcap.py FILE.mcap [--csv FILE.csv] [--samples N] [--prefix /p]
"""

import argparse
import csv
import json
import sys

import jsonschema
from mcap.reader import make_reader


def fail(errors, msg):
    if len(errors) < 50:
        errors.append(msg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mcap")
    ap.add_argument("--csv")
    ap.add_argument("--samples", type=int)
    ap.add_argument("--prefix", default="")
    args = ap.parse_args()

    errors = []
    counts = {}
    last_time = {}
    validators = {}
    columns = {}  # topic -> {field: csv column}
    messages = {}  # topic -> list of decoded messages (sample topics with --csv only)

    with open(args.mcap, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        for schema, channel, message in reader.iter_messages():
            topic = channel.topic
            if topic not in validators:
                if schema is None or schema.encoding != "jsonschema":
                    fail(errors, f"{topic}: schema encoding is not jsonschema")
                    continue
                if channel.message_encoding != "json":
                    fail(errors, f"{topic}: message encoding is not json")
                schema_doc = json.loads(schema.data)
                jsonschema.Draft202012Validator.check_schema(schema_doc)
                validators[topic] = jsonschema.Draft202012Validator(schema_doc)
                columns[topic] = {
                    k: v.get("title") for k, v in schema_doc.get("properties", {}).items()
                }
            doc = json.loads(message.data)
            for e in validators[topic].iter_errors(doc):
                fail(errors, f"{topic} @ {message.log_time}: schema: {e.message}")
            if message.publish_time != message.log_time:
                fail(errors, f"{topic}: publish_time != log_time")
            if topic in last_time and message.log_time <= last_time[topic]:
                fail(errors, f"{topic}: log_time not strictly increasing at {message.log_time}")
            last_time[topic] = message.log_time
            counts[topic] = counts.get(topic, 0) + 1
            if "t_s" in doc and round(doc["t_s"] * 1e9) != message.log_time:
                fail(errors, f"{topic}: log_time {message.log_time} != t_s {doc['t_s']} s")
            if args.csv and "t_s" in doc:
                messages.setdefault(topic, []).append(doc)

        metadata = [
            {"name": m.name, "metadata": dict(m.metadata)} for m in reader.iter_metadata()
        ]
        attachments = [
            {"name": a.name, "media_type": a.media_type, "data": a.data.decode("utf-8")}
            for a in reader.iter_attachments()
        ]
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            fail(errors, "no summary statistics")
        elif summary.statistics.message_count != sum(counts.values()):
            fail(errors, "summary message count differs from the messages read")

    sample_topics = [
        t for t in counts if t.startswith(args.prefix) and "/spectrum/" not in t
    ]
    if args.samples is not None:
        for t in sample_topics:
            if counts[t] != args.samples:
                fail(errors, f"{t}: {counts[t]} messages, expected {args.samples}")

    compared = 0
    if args.csv:
        with open(args.csv, newline="") as f:
            rows = list(csv.DictReader(f))
        for t in sample_topics:
            msgs = messages.get(t, [])
            if len(msgs) != len(rows):
                fail(errors, f"{t}: {len(msgs)} messages vs {len(rows)} CSV rows")
                continue
            for row, doc in zip(rows, msgs):
                if float(row["t_s"]) != doc["t_s"]:
                    fail(errors, f"{t}: t_s {doc['t_s']} vs CSV {row['t_s']}")
                for field, column in columns[t].items():
                    if field == "t_s":
                        continue
                    cell = row.get(column)
                    if cell is None:
                        fail(errors, f"{t}: no CSV column {column}")
                        continue
                    # An undefined value (continuous comfort, first 5 s) is an empty CSV cell
                    # and a field left out of the message.
                    want = None if cell == "" else float(cell)
                    got = doc.get(field)
                    if got != want:
                        fail(errors, f"{t}.{field} @ {doc['t_s']}: {got} vs CSV {cell!r}")
                    compared += 1

    json.dump(
        {
            "counts": counts,
            "metadata": metadata,
            "attachments": attachments,
            "values_compared": compared,
            "errors": errors,
        },
        sys.stdout,
    )
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
