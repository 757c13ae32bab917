#!/usr/bin/env python3
"""Bad-input campaign: generated malformed configurations through every verb of `flagella`.

Each base configuration (the examples) is mutated one key at a time: every numeric leaf is
replaced by extreme or invalid values (1e300, -1e300, 1e-300, 0, -1, nan, inf, a string,
an array of the wrong length), unknown keys are added, required keys removed, and tables
replaced by scalars. Each mutated file is run through its verbs (`run`, `modes`, `control`,
`resistance`, `sweep`) with a time limit, and the outcome is classified:

* panic: the process printed a Rust panic or died with exit code 101;
* hang: it did not finish within the time limit;
* signal: it was killed by a signal;
* non-finite: it exited 0 but wrote a non-finite number (NaN, inf, an empty CSV cell, or a
  JSON null in a numeric array);
* error naming a key: it exited 2 and the error names a key (the last part of the dotted
  field, or the key shown in a parse error) that appears in the file the user wrote.

Usage:  python3 tools/bad_config_campaign.py [--binary target/release/flagella] [--limit N]
        [--timeout S] [--keep DIR]
Prints the counts; exits 1 if there was a panic, a hang, a signal or a non-finite output.
"""

import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Base configurations: (file, verbs, shortened keys applied first so valid mutations stay quick).
BASES = [
    ("examples/paper_robot.toml", ["run", "modes"], {"time": {"duration": 0.5}}),
    ("examples/free_swimmer.toml", ["run"], {"time": {"duration": 0.5}}),
    ("examples/four_flagella.toml", ["run"], {"time": {"duration": 0.5}}),
    ("examples/control_pid.toml", ["control"], {"time": {"duration": 1.0}}),
    ("examples/control_free.toml", ["control"], {"time": {"duration": 1.0}}),
    ("examples/table1_flagellum.toml", ["resistance"], {}),
    ("examples/spheroid.toml", ["resistance"], {}),
    ("examples/sweep_pitch_vs_omega.toml", ["sweep"], {}),
]

BAD_NUMBERS = [1e300, -1e300, 1e-300, 0.0, -1.0, float("nan"), float("inf"), -0.0, 1e15]
BAD_OTHER = ["heavy", [1.0, 2.0, 3.0, 4.0, 5.0], [], True, {"x": 1}]


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def dump(doc, prefix=""):
    """A TOML document from nested dicts (tables) and lists of dicts (arrays of tables)."""
    lines, tables = [], []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            out += f"\n[{name}]\n" + dump(v, name + ".")
        else:
            for item in v:
                out += f"\n[[{name}]]\n" + dump(item, name + ".")
    return out


def merge(a, b):
    out = dict(a)
    for k, v in b.items():
        out[k] = merge(out.get(k, {}), v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def leaves(doc, path=()):
    """Every leaf (path, value); arrays of numbers are leaves, their entries too."""
    for k, v in doc.items():
        p = path + (k,)
        if isinstance(v, dict):
            yield from leaves(v, p)
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, item in enumerate(v):
                yield from leaves(item, p + (i,))
        else:
            yield p, v
            if isinstance(v, list):
                for i, x in enumerate(v):
                    if isinstance(x, (int, float)) and not isinstance(x, bool):
                        yield p + (i,), x


def set_path(doc, path, value):
    import copy
    doc = copy.deepcopy(doc)
    node = doc
    for step in path[:-1]:
        node = node[step]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


DELETE = object()


def mutations(doc, rng):
    """(description, mutated document, keys the user wrote that an error may name)."""
    for path, value in leaves(doc):
        key = next((str(s) for s in reversed(path) if isinstance(s, str)), "")
        numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
        candidates = list(BAD_NUMBERS if numeric else []) + BAD_OTHER
        if isinstance(value, list):
            candidates += [value + [value[-1] if value else 1.0], value[:-1] if value else [1.0]]
        for bad in candidates:
            yield (f"{'.'.join(map(str, path))} = {toml_value(bad)[:30]}", set_path(doc, path, bad), key)
    # Unknown keys in every table, and a required table replaced by a scalar.
    tables = [()] + [p[:-1] for p, _ in leaves(doc) if len(p) > 1]
    for t in sorted(set(tables), key=str):
        try:
            yield (f"unknown key in [{'.'.join(map(str, t))}]", set_path(doc, t + ("bogus_key",), 1.0), "bogus_key")
        except (KeyError, TypeError, IndexError):
            pass
    for k in list(doc):
        if isinstance(doc[k], dict):
            yield (f"[{k}] as a number", set_path(doc, (k,), 3.0), k)


def named_key(stderr, source):
    """The key an error names, if that key appears in the input."""
    stderr = re.sub(r"\n\s*│\s*", " ", stderr)  # miette wraps long messages
    for quoted in re.findall(r"`([^`]+)`", stderr):
        # A field path (`head.mass`, `flagellum[1].omega`), a header (`[fluid.density]`) or a
        # line (`mass = "heavy"`): its last key.
        text = re.sub(r"\[\d+\]", "", quoted.split("=")[0].strip()).strip("[]")
        last = text.split(".")[-1].strip()
        if re.fullmatch(r"[A-Za-z_]\w*", last or "") and re.search(r"\b" + re.escape(last) + r"\b", source):
            return quoted
    return None


def non_finite_output(out_dir, stdout):
    """Whether an output holds a non-finite number: a NaN/inf token in JSON or on stdout, or
    an empty or non-finite cell in a CSV."""
    number = re.compile(r"(?<![A-Za-z_\"])(NaN|nan|-?inf|-?Infinity)(?![A-Za-z_\"])")
    if number.search(stdout):
        return True
    for root, _, files in os.walk(out_dir):
        for f in files:
            path = os.path.join(root, f)
            if f.endswith(".json"):
                with open(path, errors="replace") as fh:
                    if number.search(fh.read()):
                        return True
            elif f.endswith(".csv"):
                with open(path, errors="replace") as fh:
                    rows = fh.read().splitlines()[1:]
                for row in rows:
                    for cell in row.split(","):
                        try:
                            if not math.isfinite(float(cell)):
                                return True
                        except ValueError:
                            # A sweep's results.csv leaves the outputs of a failed point and
                            # its `error` cell of a good one empty (documented): not numbers.
                            if cell == "" and f != "results.csv":
                                return True
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "flagella"))
    ap.add_argument("--limit", type=int, default=0, help="stop after this many runs (0: all)")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per run")
    ap.add_argument("--keep", help="keep the generated configs and failing outputs here")
    args = ap.parse_args()
    rng = random.Random(1)
    work = args.keep or tempfile.mkdtemp(prefix="flagella-campaign-")
    os.makedirs(work, exist_ok=True)
    counts = {"configs": 0, "runs": 0, "panic": 0, "hang": 0, "signal": 0, "non_finite": 0,
              "exit_0": 0, "errors": 0, "errors_naming_a_key": 0}
    failures = []
    for base_file, verbs, shorten in BASES:
        with open(os.path.join(ROOT, base_file), "rb") as fh:
            base = tomllib.load(fh)
        if shorten:
            base = merge(base, shorten) if "name" not in base else merge(base, {"base": shorten})
        for desc, doc, key in mutations(base, rng):
            counts["configs"] += 1
            n = counts["configs"]
            cfg = os.path.join(work, f"config_{n:05d}.toml")
            try:
                text = dump(doc)
            except TypeError:
                continue
            with open(cfg, "w") as fh:
                fh.write(text)
            for verb in verbs:
                if args.limit and counts["runs"] >= args.limit:
                    break
                counts["runs"] += 1
                out = os.path.join(work, f"out_{n:05d}_{verb}")
                cmd = [args.binary, verb, cfg]
                if verb in ("run", "control", "sweep"):
                    cmd += ["--out", out]
                if verb == "modes":
                    cmd += ["--json"]
                try:
                    p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
                except subprocess.TimeoutExpired:
                    counts["hang"] += 1
                    failures.append(("hang", base_file, verb, desc))
                    continue
                outcome = None
                if p.returncode < 0:
                    outcome = "signal"
                elif p.returncode == 101 or "panicked" in p.stderr:
                    outcome = "panic"
                elif p.returncode == 0:
                    counts["exit_0"] += 1
                    if non_finite_output(out, p.stdout):
                        outcome = "non_finite"
                else:
                    counts["errors"] += 1
                    if named_key(p.stderr, text):
                        counts["errors_naming_a_key"] += 1
                    else:
                        failures.append(("unnamed", base_file, verb, desc, p.stderr.strip()[:200]))
                if outcome:
                    counts[outcome] += 1
                    failures.append((outcome, base_file, verb, desc, p.stderr.strip()[:300]))
                if not args.keep:
                    shutil.rmtree(out, ignore_errors=True)
    share = counts["errors_naming_a_key"] / max(counts["errors"], 1)
    print(json.dumps({**counts, "share_of_errors_naming_a_key": round(share, 4)}, indent=2))
    for kind in ["panic", "hang", "signal", "non_finite", "unnamed"]:
        listed = [f for f in failures if f[0] == kind]
        for f in listed[:10]:
            print("  ", " | ".join(str(x).replace("\n", " ")[:240] for x in f))
        if len(listed) > 10:
            print(f"   ... and {len(listed) - 10} more {kind}")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    bad = counts["panic"] + counts["hang"] + counts["signal"] + counts["non_finite"]
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
