"""The results page's tables from the files the analyses wrote: every block of docs/results.md
between `<!-- from PATH -->` and `<!-- end PATH -->` becomes PATH's text, byte for byte (PATH is
relative to the repository: a table that a campaign's analysis wrote under docs/results/).

    scripts/results_page.py            the page remade (through a unique temporary, renamed over it)
    scripts/results_page.py --check    exit 1 with one line per block that is not its file's

So no table on the page is typed by hand, and rerunning a campaign's analyses, then this, remakes
them. A marker without its pair, a path outside the repository or a missing file: one line naming
the page, the line and the reason, exit 2, the page untouched.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "workflow"))
from publish import publish  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = re.compile(r"^<!-- from (\S+) -->$")
END = re.compile(r"^<!-- end (\S+) -->$")


class PageError(Exception):
    pass


def blocks(lines, page):
    """[(path, first line of the block's text, line after it)], in page order."""
    found, open_at, open_path = [], None, None
    for n, line in enumerate(lines):
        b, e = BEGIN.match(line.rstrip("\n")), END.match(line.rstrip("\n"))
        if b:
            if open_path:
                raise PageError(f"{page}:{n + 1}: a 'from {b.group(1)}' marker inside the block of {open_path}")
            open_at, open_path = n + 1, b.group(1)
        elif e:
            if e.group(1) != open_path:
                raise PageError(f"{page}:{n + 1}: 'end {e.group(1)}' closes no 'from' marker of that path")
            found.append((open_path, open_at, n))
            open_path = None
    if open_path:
        raise PageError(f"{page}:{open_at}: the block of {open_path} has no 'end {open_path}' marker")
    return found


def source_text(path, page, line):
    full = os.path.realpath(os.path.join(ROOT, path))
    if os.path.commonpath([full, os.path.realpath(ROOT)]) != os.path.realpath(ROOT):
        raise PageError(f"{page}:{line}: {path} is outside the repository")
    if not os.path.isfile(full):
        raise PageError(f"{page}:{line}: {path} does not exist (run the campaign whose analysis writes it)")
    with open(full, encoding="utf-8") as f:
        text = f.read()
    return text if text.endswith("\n") or not text else text + "\n"


def remade(page):
    with open(page, encoding="utf-8") as f:
        lines = f.readlines()
    out, at, differ = [], 0, []
    for path, first, end in blocks(lines, page):
        text = source_text(path, page, first)
        out.extend(lines[at:first])
        out.append(text)
        if "".join(lines[first:end]) != text:
            differ.append(f"{page}:{first + 1}: the block from {path} is not that file's text (scripts/results_page.py remakes it)")
        at = end
    out.extend(lines[at:])
    return "".join(out), differ


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--page", default=os.path.join(ROOT, "docs", "results.md"))
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if a block is not its file's")
    a = ap.parse_args()
    try:
        text, differ = remade(a.page)
    except (PageError, OSError) as e:
        print(f"results_page: {e}", file=sys.stderr)
        return 2
    if a.check:
        for d in differ:
            print(d, file=sys.stderr)
        return 1 if differ else 0
    if differ:
        publish(a.page, lambda f: f.write(text))
    print(f"{os.path.relpath(a.page, ROOT)}: {len(differ)} block(s) remade")
    return 0


if __name__ == "__main__":
    sys.exit(main())
