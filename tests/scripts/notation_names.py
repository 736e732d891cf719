#!/usr/bin/python3
"""Every code name docs/notation.md gives exists (issue 47, item 6: one name per quantity, with
docs/notation.md the source).

The table's third column names code in backticks. Each is checked by its form:
  a file path (`common/units.h`, `ensemble_answer.py`)  the file exists under sim/, analysis/,
                                                        render/, scripts/ or the root
  a command-line option (`--rebalance-threshold`)       it is a string in a program's source
  a case key (`heat.wall_radius`)                       its last part is a quoted key in sim/case
  a log series (`temperature@v`)                        its quantity is a name in the code
  anything else (`thermal_class`, `NeighborList::x`,    each identifier in it is a whole word of
  `owned()`, `position - build_positions`)              the code, comments left out
Usage: notation_names.py ROOT | --self-test
"""
import pathlib
import re
import sys

CODE_DIRS = ("sim", "analysis", "render", "scripts")
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def code_names_of(notation_text):
    """The backticked snippets of the table's third column, with the row's symbol."""
    out = []
    for line in notation_text.splitlines():
        if not line.startswith("|") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        if len(cells) < 3 or cells[0] == "symbol":
            continue
        for snippet in re.findall(r"`([^`]+)`", cells[2]):
            out.append((cells[0], snippet))
    return out


def strip_comments(text, python):
    """The text with its comments blanked (line comments; C++ block comments), strings kept."""
    if python:
        return "\n".join(re.sub(r"(^|\s)#.*$", "", l) for l in text.splitlines())
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return "\n".join(re.sub(r"(^|[^:\"])//.*$", r"\1", l) for l in text.splitlines())


class Code:
    def __init__(self, root):
        self.root = root
        self.words, self.strings, self.case_keys = set(), set(), set()
        for d in CODE_DIRS:
            for p in sorted((root / d).rglob("*")):
                if p.suffix not in (".h", ".cpp", ".py") or not p.is_file():
                    continue
                text = p.read_text(errors="replace")
                self.strings.update(re.findall(r'"([^"\n]*)"', text))
                self.strings.update(re.findall(r"'([^'\n]*)'", text) if p.suffix == ".py" else [])
                self.words.update(IDENTIFIER.findall(strip_comments(text, p.suffix == ".py")))
                if p.parts[-3:-1] == ("sim", "case") or p.parent.name == "case":
                    self.case_keys.update(re.findall(r'"([a-z_][a-z0-9_]*)"', text))

    def problem(self, snippet):
        """Why the snippet names nothing in the code, or None."""
        s = snippet.strip()
        if re.fullmatch(r"[\w./-]+\.(h|cpp|py|md|toml)", s):
            for base in ("sim", "analysis", "render", "scripts", "scripts/workflow", "."):
                if (self.root / base / s).is_file():
                    return None
            return "no such file"
        if s.startswith("--"):
            option = s.split()[0]
            return None if any(option == x or x.startswith(option + " ") or x.startswith(option + ",") for x in self.strings) \
                else "no program takes this option"
        if re.fullmatch(r"[a-z_]+(\.[a-z_]+)+", s):
            return None if s.split(".")[-1] in self.case_keys else "no such case key"
        if "@" in s:
            s = s.split("@")[0]
        missing = [w for w in IDENTIFIER.findall(s) if w not in self.words]
        return None if not missing else "not in the code: " + ", ".join(missing)


def check(root):
    notation = (root / "docs" / "notation.md").read_text()
    code = Code(root)
    names = code_names_of(notation)
    bad = [(sym, s, code.problem(s)) for sym, s in names if code.problem(s)]
    for sym, s, why in bad:
        print(f"docs/notation.md: the row '{sym}' names `{s}`: {why}")
    if not names:
        print("docs/notation.md: no code names found (its table's third column)")
        return 1
    print(f"notation_names: {len(names)} code names, {len(bad)} not found")
    return 1 if bad else 0


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        (root / "docs").mkdir()
        (root / "sim" / "case").mkdir(parents=True)
        (root / "sim" / "common").mkdir()
        (root / "sim" / "common" / "units.h").write_text(
            "// kelvin_offset_in_a_comment\ninline constexpr double kelvin_offset = 273.15;\n"
            "struct NeighborList { int tangential_overlaps; };\nauto o = \"--rebalance-threshold\";\n")
        (root / "sim" / "case" / "loader.cpp").write_text('auto k = r.model("wall_radius");\n')
        rows = {"`kelvin_offset` (`common/units.h`)": True, "`NeighborList::tangential_overlaps`": True,
                "`--rebalance-threshold`": True, "`heat.wall_radius`": True, "`kelvin_offset@v`": True,
                "`kelvin_offset_in_a_comment`": False, "`common/nothing.h`": False, "`--no-such`": False,
                "`heat.no_such_key`": False, "`effective.modulus`": False}
        for row, good in rows.items():
            (root / "docs" / "notation.md").write_text("| symbol | meaning | code name |\n|---|---|---|\n| x | y | " + row + " |\n")
            got = check(root) == 0
            if got != good:
                print(f"self-test: the row {row} was {'passed' if got else 'refused'}, expected otherwise")
                return 1
    print("self-test: the checker passes real names and refuses each kind of missing one")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: notation_names.py ROOT | --self-test")
    sys.exit(self_test() if sys.argv[1] == "--self-test" else check(pathlib.Path(sys.argv[1])))
