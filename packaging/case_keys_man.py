#!/usr/bin/python3
"""tumble-case(5), the case file's man page, from the case-key table as `tumble-sim --case-keys`
prints it (markdown: an introduction, then one table row per key), so that the page and
docs/case-keys.md are the one table (sim/case/case_keys.h).

    tumble-sim --case-keys | packaging/case_keys_man.py VERSION > tumble-case.5
"""
import re
import sys


def roff(text):
    """Markdown inline text as roff: code spans bold, backslashes and hyphens escaped."""
    text = text.replace("\\", "\\e").replace("-", "\\-")
    text = re.sub(r"`([^`]*)`", r"\\fB\1\\fR", text)
    return text.replace("≤", "<=").replace("≥", ">=")


def line(text):
    """A roff text line: one starting with a dot or a quote is protected."""
    return "\\&" + text if text[:1] in (".", "'") else text


def rows(markdown):
    """The table's rows as dicts, and the introduction's paragraphs."""
    intro, keys, header = [], [], None
    for raw in markdown.splitlines():
        if raw.startswith("|"):
            cells = [c.strip() for c in raw.strip().strip("|").split("|")]
            if header is None:
                header = cells
            elif not set("".join(cells)) <= set("-: "):
                keys.append(dict(zip(header, cells)))
        elif raw and not raw.startswith("#"):
            intro.append(raw)
    if header is None or not keys:
        sys.exit("case_keys_man.py: no key table in the input (expected tumble-sim --case-keys)")
    return " ".join(intro), keys


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: tumble-sim --case-keys | case_keys_man.py VERSION")
    intro, keys = rows(sys.stdin.read())
    out = [f'.TH TUMBLE-CASE 5 "" "tumble {sys.argv[1]}" "File Formats"',
           ".SH NAME", "tumble-case \\- the case file of tumble-sim (TOML): every key",
           ".SH SYNOPSIS", "tumble-sim \\fICASE.toml\\fR [\\fB\\-\\-set\\fR \\fIKEY\\fR=\\fIVALUE\\fR]...",
           ".SH DESCRIPTION", line(roff(intro)), ".SH KEYS"]
    for k in keys:
        facts = [k.get("type", "")]
        default = k.get("default", "")
        for name, label in (("unit", "unit"), ("default", "default"), ("bounds", "bounds")):
            if name == "default" and default in ("required", "(optional)"):
                facts.append(default.strip("()"))
            elif k.get(name):
                facts.append(f"{label} {k[name]}")
        if k.get("heat-only"):
            facts.append("heat-only")
        out += [".TP", line(roff(k["key"])), line(roff("; ".join(f for f in facts if f))), ".br", line(roff(k.get("what", "")))]
    out += [".SH SEE ALSO", "tumble\\-sim(1), tumble\\-analyze(1), tumble\\-render(1)"]
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
