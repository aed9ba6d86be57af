"""What the project's Python tool tests share: the repository root, a check that collects failures instead
of stopping at the first, and the summary line and exit status CTest reads."""
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def finish(name):
    """Prints every failure and a summary, and exits 1 if any check failed."""
    for f in failures:
        print("FAIL:", f)
    print(f"{'FAILED' if failures else 'ok'}: {name} ({len(failures)} failures)")
    sys.exit(1 if failures else 0)
