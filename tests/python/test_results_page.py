"""scripts/results_page.py: on a made-up page in a temporary folder, a block is remade as its file's
text and nothing outside the blocks moves; --check passes then, and fails on a block edited by hand;
bad markers and a missing file get one line naming the page and the line, exit 2, the page
untouched. Then the real docs/results.md: every block is its file's, byte for byte."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "results_page.py")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory(dir=os.path.join(ROOT, "docs")) as folder:  # inside the repository, as the paths are
    table = os.path.join(folder, "table.md")
    rel = os.path.relpath(table, ROOT)
    with open(table, "w") as f:
        f.write("| a | b |\n|---|---|\n| 1 | 2 |\n")
    page = os.path.join(folder, "page.md")
    before, after = "# Page\n\nProse 0.5 K.\n\n", "\nMore prose.\n"
    with open(page, "w") as f:
        f.write(f"{before}<!-- from {rel} -->\n| a | b |\n| typed | by hand |\n<!-- end {rel} -->\n{after}")
    check = run("--page", page, "--check")
    assert check.returncode == 1 and f"{page}:6: the block from {rel}" in check.stderr, check.stderr
    made = run("--page", page)
    assert made.returncode == 0, made.stderr
    with open(page) as f:
        assert f.read() == f"{before}<!-- from {rel} -->\n| a | b |\n|---|---|\n| 1 | 2 |\n<!-- end {rel} -->\n{after}"
    assert run("--page", page, "--check").returncode == 0
    assert not [n for n in os.listdir(folder) if n.endswith(".tmp")]  # no temporary left

    for text, line, reason in [
        (f"<!-- from {rel} -->\nx\n", 1, "has no 'end"),
        (f"<!-- end {rel} -->\n", 1, "closes no 'from' marker"),
        (f"<!-- from {rel} -->\n<!-- from {rel} -->\n", 2, "inside the block"),
        ("<!-- from docs/no-such-table.md -->\n<!-- end docs/no-such-table.md -->\n", 1, "does not exist"),
        ("<!-- from ../outside.md -->\n<!-- end ../outside.md -->\n", 1, "outside the repository"),
    ]:
        with open(page, "w") as f:
            f.write(text)
        for args in (["--page", page], ["--page", page, "--check"]):
            r = run(*args)
            assert r.returncode == 2 and r.stderr.count("\n") == 1 and f"{page}:{line}: " in r.stderr and reason in r.stderr, (text, r.stderr)
        with open(page) as f:
            assert f.read() == text  # untouched

real = run("--check")
assert real.returncode == 0, real.stderr
print("results_page.py: blocks remade, edits by hand caught, bad markers refused; docs/results.md is its files'")
