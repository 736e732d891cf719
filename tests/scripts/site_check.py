#!/usr/bin/python3
"""The documentation site (scripts/site) checked as a reader meets it: every page opened in
headless Chromium from disk, every image on it loaded, nothing on the console, and no internal link
or resource (href, src) pointing at a file the site lacks. A deliberately broken site is checked
the same way first, so that the check can fail.

    tests/scripts/site_check.py SITE_DIR      exit 0: every page good; 1: the problems, one a line
    tests/scripts/site_check.py --self-test
"""
import concurrent.futures
import html.parser
import os
import re
import subprocess
import sys
import tempfile
import urllib.parse

CHECKER = ("<script>window.__errors=0;addEventListener('error',function(){window.__errors++},true);"
           "var __e=console.error;console.error=function(){window.__errors++;__e.apply(console,arguments)};"
           "addEventListener('load',function(){var im=[].slice.call(document.images),b=im.filter(function(i)"
           "{return !(i.complete&&i.naturalWidth>0)}).length;document.documentElement.setAttribute('data-check',"
           "'images='+im.length+' broken='+b+' errors='+window.__errors)});</script>")


class References(html.parser.HTMLParser):
    """Every href and src of a page."""

    def __init__(self):
        super().__init__()
        self.found = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("href", "src") and value:
                self.found.append(value)


def missing_targets(page, site):
    """The internal references of `page` whose file is not in the site."""
    refs = References()
    with open(page, encoding="utf-8") as f:
        refs.feed(f.read())
    bad = []
    for ref in refs.found:
        parts = urllib.parse.urlsplit(ref)
        if parts.scheme or parts.netloc or ref.startswith(("#", "data:", "mailto:", "javascript:")):
            continue  # external, or within the page: a site that reaches nothing outside has none of the first
        target = os.path.normpath(os.path.join(os.path.dirname(page), urllib.parse.unquote(parts.path)))
        if os.path.isdir(target):
            target = os.path.join(target, "index.html")
        if not target.startswith(os.path.abspath(site)) or not os.path.exists(target):
            bad.append(ref)
    return bad


def external_references(page):
    refs = References()
    with open(page, encoding="utf-8") as f:
        refs.feed(f.read())
    return [r for r in refs.found if urllib.parse.urlsplit(r).scheme in ("http", "https") and not r.startswith("http://localhost")]


def load(page):
    """(images, broken, errors, console lines) of the page opened in headless Chromium."""
    with open(page, encoding="utf-8") as f:
        text = f.read()
    head = text.find("<head>")
    at = head + 6 if head >= 0 else 0
    fd, copy = tempfile.mkstemp(prefix=".checked-", suffix=".html", dir=os.path.dirname(page))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text[:at] + CHECKER + text[at:])
        r = subprocess.run(["timeout", "120", "chromium", "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr",
                            "--v=0", "--virtual-time-budget=3000", "--dump-dom", "file://" + copy],
                           capture_output=True, text=True)
    finally:
        os.unlink(copy)
    m = re.search(r'data-check="images=(\d+) broken=(\d+) errors=(\d+)"', r.stdout)
    console = sum(":CONSOLE" in line for line in r.stderr.splitlines())
    if not m:
        return None, None, None, console
    return int(m.group(1)), int(m.group(2)), int(m.group(3)), console


def check_page(page, site):
    problems = []
    rel = os.path.relpath(page, site)
    for ref in missing_targets(page, site):
        problems.append(f"{rel}: a link or resource to {ref}, which the site does not have")
    for ref in external_references(page):
        if not ref.startswith("https://www.mkdocs.org"):  # the theme's footer credit, a link (never fetched)
            problems.append(f"{rel}: refers outside the site: {ref}")
    images, broken, errors, console = load(page)
    if images is None:
        problems.append(f"{rel}: Chromium did not report the page loaded")
    else:
        if broken:
            problems.append(f"{rel}: {broken} of {images} images did not load")
        if errors:
            problems.append(f"{rel}: {errors} errors on the page")
    if console:
        problems.append(f"{rel}: {console} console lines")
    return problems


def check_site(site):
    pages = sorted(os.path.join(d, n) for d, _, files in os.walk(site) for n in files if n.endswith(".html"))
    if not pages:
        return [f"{site}: no page"]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, os.cpu_count() or 1)) as pool:
        results = list(pool.map(lambda p: check_page(p, site), pages))
    return [problem for page in results for problem in page]


def self_test():
    """A broken site must be found broken on each count, a good one good."""
    with tempfile.TemporaryDirectory() as d:
        good = os.path.join(d, "good")
        os.makedirs(os.path.join(good, "img"))
        with open(os.path.join(good, "img", "a.svg"), "w") as f:
            f.write('<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4"><rect width="4" height="4"/></svg>')
        with open(os.path.join(good, "index.html"), "w") as f:
            f.write('<!DOCTYPE html><html><head></head><body><img src="img/a.svg"><a href="other.html#x">o</a></body></html>')
        with open(os.path.join(good, "other.html"), "w") as f:
            f.write('<!DOCTYPE html><html><head></head><body><a href="index.html">back</a></body></html>')
        assert check_site(good) == [], check_site(good)
        bad = os.path.join(d, "bad")
        os.makedirs(bad)
        with open(os.path.join(bad, "index.html"), "w") as f:
            f.write('<!DOCTYPE html><html><head></head><body><img src="missing.png"><a href="gone.html">g</a>'
                    "<script>console.error('boom')</script></body></html>")
        found = " ".join(check_site(bad))
        for expected in ("gone.html, which the site does not have", "1 of 1 images did not load", "errors on the page",
                         "console lines"):
            assert expected in found, (expected, found)
    print("site_check self-test: a broken site is found broken on each count, a good one good")


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return 0
    if len(sys.argv) != 2:
        print("usage: site_check.py SITE_DIR | --self-test", file=sys.stderr)
        return 2
    problems = check_site(os.path.abspath(sys.argv[1]))
    for p in problems:
        print(p)
    print(f"site_check: {'no problem' if not problems else str(len(problems)) + ' problems'} in {sys.argv[1]}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
