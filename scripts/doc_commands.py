#!/usr/bin/env python3
"""The doc-test: every command shown in README.md and docs/*.md runs as shown.

    doc_commands.py commands VFE_BINARY   run every fenced ```sh block, line by line
    doc_commands.py keys VFE_BINARY       docs/experiments.md's key table equals `vfe sweep --list-keys`

`commands` runs each block in a fresh, empty working directory that sees the source tree's shipped
files (experiments/, data/, analysis/, models/, scripts/ as links), `build/bin/vfe` and `vfe` on PATH
(both the binary under test). Lines run in order with bash -e, so a block's later lines may use what
its earlier lines wrote; a `\\` at the end of a line continues it. Every `vfe sweep` runs with
`--trials 2` (replacing a `--trials N` shown) and every `vfe design` with `--max-evaluations 20`, so a
block costs seconds: the doc-test checks that a command runs, the statistical tests check what the full
runs give.

A block identical to one that already ran (the same commands: each block runs in a fresh sandbox,
and vfe is deterministic) is reported with the place it ran and not run again.

A block that must not run here is marked by the line `<!-- doc-test: skip: REASON -->` right above
its fence (e.g. `scripts/test.sh`, which runs this test). Marks are few by design: the test fails on
a mark without a reason, or on more than MAX_SKIPPED marks in all.
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
MAX_SKIPPED = 2
SKIP_MARK = re.compile(r"<!-- doc-test: skip:(.*)-->\s*$")
FENCE = re.compile(r"^```(\w*)\s*$")
KEYS_BEGIN = "<!-- vfe sweep --list-keys: begin -->"
KEYS_END = "<!-- vfe sweep --list-keys: end -->"


def blocks(page):
    """(first line number, skip reason or None, [command lines]) of each ```sh block of a page."""
    lines = page.read_text().split("\n")
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        lang, start = m.group(1), i + 1
        j = start
        while j < len(lines) and not FENCE.match(lines[j]):
            j += 1
        if lang == "sh":
            mark = SKIP_MARK.match(lines[i - 1]) if i > 0 else None
            reason = mark.group(1).strip() if mark else None
            commands, pending = [], ""
            for line in lines[start:j]:
                if line.rstrip().endswith("\\"):
                    pending += line.rstrip()[:-1] + " "
                    continue
                command = (pending + line).strip()
                pending = ""
                if command and not command.startswith("#"):
                    commands.append(command)
            yield start, reason, commands
        i = j + 1


def small(command):
    """The command with every `vfe sweep` limited to 2 trials per sweep point and every `vfe design` to
    20 predictions per template (the shipped designs then find a plan, not always their shortest)."""
    parts = re.split(r"(;|&&)", command)
    out = []
    for part in parts:
        if re.match(r"\s*(build/bin/)?vfe sweep\b", part) and "--list-keys" not in part:
            code, hash_, comment = part.partition("#")
            code = re.sub(r"--trials\s+\d+", "", code).rstrip() + " --trials 2 "
            part = code + hash_ + comment
        elif re.match(r"\s*(build/bin/)?vfe design\b", part):
            code, hash_, comment = part.partition("#")
            code = re.sub(r"--max-evaluations\s+\d+", "", code).rstrip() + " --max-evaluations 20 "
            part = code + hash_ + comment
        out.append(part)
    return "".join(out)


def sandbox(binary, workdir):
    for name in ("experiments", "data", "analysis", "models", "scripts", "docs"):
        (workdir / name).symlink_to(ROOT / name)
    (workdir / "build" / "bin").mkdir(parents=True)
    (workdir / "build" / "bin" / "vfe").symlink_to(binary)
    (workdir / "path").mkdir()
    (workdir / "path" / "vfe").symlink_to(binary)


def run_commands(binary):
    failures, skipped, ran = [], [], 0
    already = {}  # commands of a block that ran -> where
    for page in PAGES:
        rel = page.relative_to(ROOT)
        for line, reason, commands in blocks(page):
            where = f"{rel}:{line}"
            if reason is not None:
                if not reason:
                    failures.append(f"{where}: skip mark without a reason")
                skipped.append(where)
                continue
            if tuple(commands) in already:
                print(f"{where}: ok: the same block as {already[tuple(commands)]}", flush=True)
                continue
            already[tuple(commands)] = where
            with tempfile.TemporaryDirectory(prefix="vfe_doc_") as tmp:
                workdir = pathlib.Path(tmp)
                sandbox(binary, workdir)
                env = dict(os.environ, PATH=f"{workdir / 'path'}:{os.environ['PATH']}")
                for command in commands:
                    ran += 1
                    shown = small(command)
                    r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", shown], cwd=workdir,
                                       env=env, capture_output=True, text=True, timeout=600)
                    status = "ok" if r.returncode == 0 else f"FAILED (exit {r.returncode})"
                    print(f"{where}: {status}: {shown}", flush=True)
                    if r.returncode != 0:
                        failures.append(f"{where}: `{command}` exited {r.returncode}:\n"
                                        f"{r.stdout[-2000:]}{r.stderr[-2000:]}")
                        break
    if len(skipped) > MAX_SKIPPED:
        failures.append(f"{len(skipped)} blocks marked skip (at most {MAX_SKIPPED}): {skipped}")
    print(f"{ran} commands run, {len(skipped)} blocks skipped ({', '.join(skipped)})")
    return failures


def check_keys(binary):
    text = (ROOT / "docs" / "experiments.md").read_text()
    if KEYS_BEGIN not in text or KEYS_END not in text:
        return [f"docs/experiments.md: no `{KEYS_BEGIN}` ... `{KEYS_END}` section"]
    shown = text.split(KEYS_BEGIN, 1)[1].split(KEYS_END, 1)[0].strip("\n")
    listed = subprocess.run([binary, "sweep", "--list-keys"], capture_output=True, text=True,
                            check=True).stdout.strip("\n")
    if shown == listed:
        print(f"docs/experiments.md key table equals `vfe sweep --list-keys` "
              f"({len(listed.splitlines())} lines)")
        return []
    a, b = shown.splitlines(), listed.splitlines()
    for k in range(max(len(a), len(b))):
        if k >= len(a) or k >= len(b) or a[k] != b[k]:
            return [f"docs/experiments.md key table differs from `vfe sweep --list-keys` at table "
                    f"line {k + 1}:\n  docs: {a[k] if k < len(a) else '(end)'}\n"
                    f"  vfe:  {b[k] if k < len(b) else '(end)'}\n"
                    f"(regenerate it with `vfe sweep --list-keys`)"]
    return []


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("commands", "keys"):
        sys.exit(__doc__)
    binary = str(pathlib.Path(sys.argv[2]).resolve())
    failures = run_commands(binary) if sys.argv[1] == "commands" else check_keys(binary)
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
