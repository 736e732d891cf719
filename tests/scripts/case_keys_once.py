#!/usr/bin/python3
"""The case key table (sim/case/case_keys.h) is the only place a key's name is written where the
case is read (issue 47, item 2): no other file of sim/case/ holds a key's name as a string literal,
and no file of sim/case/, sim/core/ or sim/main.cpp writes a key's dotted path ("heat.enabled") in
one. (The log's attribute names, log/log_schema.h, are the log's own names, read by every program.)
Usage: case_keys_once.py ROOT | --self-test
"""
import pathlib
import re
import sys


def key_names(table_text):
    return set(re.findall(r'^  X\(\w+, [^,]+, "([^"]+)"', table_text, re.M))


def section_keys(table_text):
    """(section, key) pairs: the top-level sections' names and their keys' names."""
    ids = {}
    pairs = set()
    for ident, parent, name in re.findall(r'^  X\((\w+), ([^,]+), "([^"]+)"', table_text, re.M):
        ids[ident] = name
        if parent != "nullptr":
            pairs.add((ids.get(parent.lstrip("&"), ""), name))
    return pairs


def sources(root):
    for d in ("sim/case", "sim/core"):
        yield from sorted((root / d).glob("*.h"))
        yield from sorted((root / d).glob("*.cpp"))
    yield root / "sim" / "main.cpp"


def check(root):
    table = root / "sim" / "case" / "case_keys.h"
    names = key_names(table.read_text())
    if len(names) < 10:
        print(f"{table}: found {len(names)} keys in the table: not the table this check reads")
        return 1
    pairs = section_keys(table.read_text())
    bad = []
    for p in sources(root):
        if not p.is_file() or p.name in ("case_keys.h", "case_keys.cpp"):
            continue
        for n, line in enumerate(p.read_text().splitlines(), 1):
            code = re.sub(r"//.*$", "", line)
            for literal in re.findall(r'"([^"\\]*)"', code):
                if literal in names and p.parent.name == "case":
                    bad.append(f"{p.relative_to(root)}:{n}: the key name \"{literal}\" is written here; take it from its record (case/case_keys.h)")
                for a, b in re.findall(r"\b([a-z_0-9]+)\.([a-z_0-9]+)\b", literal):
                    if (a, b) in pairs:
                        bad.append(f"{p.relative_to(root)}:{n}: the key {a}.{b} is written here; take it from its record (key_pattern)")
    for b in bad:
        print(b)
    print(f"case_keys_once: {len(names)} key names, {len(bad)} written outside the table")
    return 1 if bad else 0


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        case = root / "sim" / "case"
        case.mkdir(parents=True)
        (case / "case_keys.h").write_text('  X(sec, nullptr, "sec", table)\n' +
                                          "".join(f'  X(k{i}, &sec, "key_{i}", number)\n' for i in range(12)))
        (case / "loader.cpp").write_text('auto v = r.number(keys::k1); // "key_1" in a comment is fine\n')
        if check(root) != 0:
            print("self-test: a loader reading through the records was refused")
            return 1
        (case / "loader.cpp").write_text('auto v = r.number("key_1");\n')
        if check(root) == 0:
            print("self-test: a key name written in the loader was passed")
            return 1
        (case / "loader.cpp").write_text('throw InputError(file + ": sec.key_3: bad");\n')
        if check(root) == 0:
            print("self-test: a key's dotted path written in a message was passed")
            return 1
    print("self-test: names through the records pass, a name written elsewhere is refused")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: case_keys_once.py ROOT | --self-test")
    sys.exit(self_test() if sys.argv[1] == "--self-test" else check(pathlib.Path(sys.argv[1])))
