"""The one line that ends tests/run.sh: per phase, how many tests passed,
failed and were ignored, the failing tests by name, and what was skipped for
want of a tool. Exits 1 when a test failed or a phase did not finish (a
build error leaves no "test result" line), 0 otherwise."""

import argparse
import pathlib
import re
import sys

# A test that measures its own process re-runs itself alone in a child of
# the test binary (common::in_own_process), which prints a result line of
# its own with the rest filtered out: those are counted once, by the parent.
RESULT = re.compile(r"test result: (\w+)\. (\d+) passed; (\d+) failed; (\d+) ignored; \d+ measured; 0 filtered out")
FAILED = re.compile(r"^test (\S+) \.\.\. FAILED$", re.M)

ap = argparse.ArgumentParser()
ap.add_argument("logs", nargs="+")
ap.add_argument("--skipped")
ap.add_argument("--failed", type=int, default=0, help="1 when a phase exited non-zero")
a = ap.parse_args()

parts, names, bad = [], [], bool(a.failed)
for log in a.logs:
    phase = pathlib.Path(log).stem
    text = pathlib.Path(log).read_text(errors="replace") if pathlib.Path(log).exists() else ""
    counts = [tuple(int(x) for x in m.groups()[1:]) for m in RESULT.finditer(text)]
    passed, failed, ignored = (sum(c[i] for c in counts) for i in range(3))
    names += [f"{phase}:{m}" for m in FAILED.findall(text)]
    if not counts:
        parts.append(f"{phase} did not run to its end (see {log})")
        bad = True
    else:
        parts.append(f"{phase} {passed} passed, {failed} failed, {ignored} ignored")
        bad |= failed > 0
skipped = []
if a.skipped and pathlib.Path(a.skipped).exists():
    skipped = [l.strip() for l in pathlib.Path(a.skipped).read_text().splitlines() if l.strip()]
line = "TESTS " + ("FAILED" if bad else "PASSED") + ": " + "; ".join(parts)
line += "; failed: " + (", ".join(names) if names else "none")
line += "; skipped: " + (", ".join(skipped) if skipped else "none")
print(line)
sys.exit(1 if bad else 0)
