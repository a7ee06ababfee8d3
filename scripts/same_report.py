#!/usr/bin/env python3
"""Whether two barn-eval reports hold the same results: every field equal except the wall
clock (summary.wall_seconds). Prints the first differences; exit status 0 when the same,
1 when not. Used to show that a change left behaviour untouched.

  scripts/same_report.py NEW.json COMMITTED.json [--digits N]

--digits N compares numbers at N significant digits (for reports written with different
number formatting); by default numbers must be equal exactly as parsed. --results compares
the results only (worlds and summary), not the configuration the report records. --ignore
KEY (repeatable) leaves a field out wherever it appears: a field one report has and the
other lacks (e.g. tracking_error_true, which reports made before it was added lack)."""
import argparse
import json
import sys


def differences(a, b, path="", digits=None, ignore=()):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if (path == ".summary" and key == "wall_seconds") or key in ignore:
                continue
            if key not in a or key not in b:
                yield f"{path}.{key}: only in {'the second' if key not in a else 'the first'}"
                continue
            yield from differences(a[key], b[key], f"{path}.{key}", digits, ignore)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} entries vs {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=False)):  # a length mismatch is reported above
            yield from differences(x, y, f"{path}[{i}]", digits, ignore)
    elif (isinstance(a, (int, float)) and isinstance(b, (int, float))
          and not isinstance(a, bool) and not isinstance(b, bool)):
        same = a == b if digits is None else f"{a:.{digits}g}" == f"{b:.{digits}g}"
        if not same:
            yield f"{path}: {a!r} vs {b!r}"
    elif a != b:
        yield f"{path}: {a!r} vs {b!r}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--digits", type=int, default=None)
    parser.add_argument("--results", action="store_true", help="compare worlds and summary only")
    parser.add_argument("--ignore", action="append", default=[], metavar="KEY",
                        help="leave this field out wherever it appears (repeatable)")
    args = parser.parse_args()
    with open(args.first) as f:
        first = json.load(f)
    with open(args.second) as f:
        second = json.load(f)
    if args.results:
        first = {k: first.get(k) for k in ("worlds", "summary")}
        second = {k: second.get(k) for k in ("worlds", "summary")}
    found = list(differences(first, second, digits=args.digits, ignore=set(args.ignore)))
    # A field that only one report has is said once, with what to do about it, instead of
    # once per run (a report made with barn-eval --diagnostics has one per run).
    one_sided: dict[tuple[str, str], int] = {}
    listed = []
    for line in found:
        path, _, what = line.rpartition(": only in ")
        if path:
            key = (path.rsplit(".", 1)[-1], what)
            one_sided[key] = one_sided.get(key, 0) + 1
        else:
            listed.append(line)
    for (key, which), count in sorted(one_sided.items()):
        why = " (made with barn-eval --diagnostics)" if key == "diagnostics" else ""
        print(f"{key}: only in {which} report{why}, {count} place{'s' if count > 1 else ''}; "
              f"--ignore {key} compares the rest")
    for line in listed[:20]:
        print(line)
    if len(listed) > 20:
        print(f"... {len(listed) - 20} more")
    print("same results" if not found else f"{len(found)} differences")
    return 0 if not found else 1


if __name__ == "__main__":
    sys.exit(main())
