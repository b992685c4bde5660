#!/usr/bin/env python3
"""The tables of docs/validation.md, generated from what the test suite measured.

Every validation or regression case records its row through
tests/support/validation_record.hpp into one JSON-lines file per test. This
script merges them into one report (JSON) and renders each table between its
markers in the document:

    <!-- generated table A: edit the tests, not this table -->
    ...
    <!-- end of generated table A -->

  check  compare the document's tables with the records; exit 1 on drift, 77
         (a skip for ctest) when the run recorded only part of the suite,
         unless QUAKERAIL_VALIDATION_STRICT=1 (tools/test.sh), where a
         missing row is a failure
  write  rewrite the document's tables from the records
"""
import argparse
import difflib
import json
import math
import os
import re
import sys
from pathlib import Path

BEGIN = re.compile(r"^<!-- generated table (\S+): edit the tests, not this table -->$")
END = "<!-- end of generated table {} -->"
HEADER = ["case", "expected", "obtained", "error", "tolerance", "reference", "test"]


def natural(text):
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", text)]


def read_records(directory):
    """Rows by table, each table's rows in a stable order: tests by their first
    row's case, within a test in the order it recorded them."""
    files = sorted(Path(directory).glob("*.jsonl")) if Path(directory).is_dir() else []
    by_test = {}
    for f in files:
        for number, line in enumerate(f.read_text().splitlines(), 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{f}:{number}: error: not a JSON record ({e.msg})")
            by_test.setdefault(row["test"], []).append(row)
    tables = {}
    for test in sorted(by_test, key=lambda t: natural(by_test[t][0]["case"])):
        for row in by_test[test]:
            tables.setdefault(row["table"], []).append(row)
    return tables


def number(x, digits):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "not finite"
    if x == 0:
        return "0"
    text = f"{x:.{digits}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def with_unit(text, unit):
    return f"{text} {unit}" if unit else text


def error_text(row):
    if row["obtained"] is None:
        return "—"
    if row["expected"] != 0 and row["relative_error"] is not None:
        percent = 100.0 * row["relative_error"]
        return "0" if percent == 0 else f"{percent:+.2g} %".replace("e-0", "e-").replace("e+0", "e")
    return with_unit(f"{row['error']:+.2g}", row["unit"])


def tolerance_text(row):
    if row["relative"]:
        return f"{100.0 * row['tolerance']:.3g} %"
    return with_unit(number(row["tolerance"], 3), row["unit"])


def render(rows):
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    previous_test = previous_reference = None
    for row in rows:
        obtained = with_unit(number(row["obtained"], row["digits"]), row["unit"])
        if not row["passed"]:
            obtained = f"**{obtained} (fails)**"
        test = "〃" if row["test"] == previous_test else f"`{row['test']}`"
        previous_test = row["test"]
        source = row["source"]
        if source.startswith(row["reference"] + ": "):  # "regression: pinned from …" says its kind once
            source = source[len(row["reference"]) + 2:]
        reference = f"{row['reference']}: {source}"
        reference_cell = "〃" if reference == previous_reference else reference
        previous_reference = reference
        cells = [row["case"], with_unit(number(row["expected"], row["digits"]), row["unit"]), obtained,
                 error_text(row), tolerance_text(row), reference_cell, test]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return lines


def blocks(document_lines):
    """(table, first line index inside, end marker index) of every generated block."""
    found = []
    for i, line in enumerate(document_lines):
        m = BEGIN.match(line)
        if not m:
            continue
        name = m.group(1)
        try:
            end = document_lines.index(END.format(name), i + 1)
        except ValueError:
            sys.exit(f"error: generated table {name} opened at line {i + 1} has no '{END.format(name)}'")
        found.append((name, i + 1, end))
    return found


def documented_cases(lines):
    return [re.split(r"(?<!\\)\|", line)[1].strip().replace("\\|", "|") for line in lines[2:] if line.startswith("|")]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=["check", "write"])
    parser.add_argument("--records", required=True, help="directory of the tests' .jsonl records")
    parser.add_argument("--document", required=True, help="docs/validation.md")
    parser.add_argument("--report", help="write the merged records here (JSON)")
    args = parser.parse_args()

    tables = read_records(args.records)
    if args.report:
        Path(args.report).write_text(json.dumps({"tables": tables}, indent=1, ensure_ascii=False) + "\n")
    document = Path(args.document).read_text().splitlines()
    found = blocks(document)
    names = [b[0] for b in found]
    problems, incomplete = [], []
    for table in sorted(set(tables) - set(names)):
        problems.append(f"table {table}: {len(tables[table])} rows recorded by "
                        f"{sorted({r['test'] for r in tables[table]})} but the document has no block for it")
    strict = os.environ.get("QUAKERAIL_VALIDATION_STRICT") == "1"
    out = list(document)
    for name, first, end in reversed(found):
        rows = tables.get(name, [])
        generated = render(rows)
        current = document[first:end]
        missing = [c for c in documented_cases(current) if c not in {r["case"] for r in rows}]
        if missing and not strict:
            incomplete.append(f"table {name}: {len(missing)} documented rows not measured in this run")
            continue
        if missing:
            problems.append(f"table {name}: documented rows no test measured: {missing}")
        if generated != current:
            diff = difflib.unified_diff(current, generated, f"{args.document} (table {name})",
                                        "measured by this run", lineterm="")
            problems.append("\n".join(diff))
        out[first:end] = generated

    if args.command == "write":
        Path(args.document).write_text("\n".join(out) + "\n")
        print(f"wrote {len(found)} tables of {args.document} from {sum(map(len, tables.values()))} records")
        return 0
    rows = sum(len(tables.get(n, [])) for n in names)
    if problems:
        print("\n\n".join(problems))
        print(f"\n{args.document} differs from what the suite measured. If the change is meant, regenerate it "
              f"after a full run:\n  tools/validation_report.py write --records {args.records} "
              f"--document {args.document}")
        return 1
    if incomplete:
        print("\n".join(incomplete))
        print(f"a partial run: checked the complete tables only ({rows} rows recorded); "
              "the whole suite (tools/test.sh) checks every row")
        return 77
    print(f"{args.document}: {len(found)} tables, {rows} rows, as measured")
    return 0


if __name__ == "__main__":
    sys.exit(main())
