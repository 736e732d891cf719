#!/usr/bin/env python3
"""Lists the functions of the project's own code (sim/, analysis/, render/ in
C++; scripts/ in Python) that run over a number of lines, longest first, and
exits non-zero when any does.

    function_lengths.py [--max N] [ROOT]
    function_lengths.py --self-test     the scanner on made-up sources whose lengths are known

A function's length is counted from the line its declaration starts on to the
line of its closing brace, both included; lambdas count towards the function
that holds them.  The scan is lexical (comments, strings and character
literals are blanked first), which is enough for this code base's style:
functions at namespace or class scope, bodies in braces.
"""
import pathlib
import re
import sys

SOURCE_FOLDERS = ("sim", "analysis", "render")
SUFFIXES = (".cpp", ".h")
PYTHON_FOLDERS = ("scripts",)


def python_functions(path):
    """(length, first line, name) of every function and method of a Python file: from its def (its
    decorators left out) to its last line, both included."""
    import ast
    tree = ast.parse(path.read_text(), str(path))
    return [(node.end_lineno - node.lineno + 1, node.lineno, node.name) for node in ast.walk(tree)
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))]


def blank_comments_and_strings(text):
    """Replaces comments, string and character literals by spaces, keeping
    newlines, so that line numbers and braces stay where they were."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()):
                out.append(c)  # digit separator, 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    blanked = "".join(out)
    # Preprocessor lines (with their continuations) are no code to count.
    return re.sub(r"(?m)^[ \t]*#(?:[^\n]*\\\n)*[^\n]*",
                  lambda m: re.sub(r"[^\n]", " ", m.group(0)), blanked)


SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|union|enum)\b")


def classify(head):
    """What a brace opens, from the text between the previous ; { or } and it."""
    head = re.sub(r"\s+", " ", head).strip()
    head = re.sub(r"^(public|private|protected) ?:", "", head).strip()
    if not head or head.startswith("#"):
        return "other"
    if re.match(r"^(extern \"C\" )?namespace\b", head) or head == 'extern':
        return "namespace"
    before_paren = head.split("(")[0]
    if SCOPE_WORDS.search(before_paren) and not re.search(r"\)\s*(const)?\s*$", head):
        return "class"
    if re.search(r"\)", head) and not re.search(r"=\s*$", head) \
            and not re.match(r"^(if|for|while|switch|catch|do|else)\b", head):
        return "function"
    return "other"


def functions(path):
    text = blank_comments_and_strings(path.read_text(encoding="utf-8"))
    lines_before = [0]
    for ch in text:
        lines_before.append(lines_before[-1] + (ch == "\n"))
    stack = []  # (kind, start line)
    head_start = 0
    found = []
    for i, ch in enumerate(text):
        if ch == ";":
            head_start = i + 1
        elif ch == "{":
            inside_function = any(kind == "function" for kind, _, _ in stack)
            kind = "other"
            if not inside_function:
                kind = classify(text[head_start:i])
            first = head_start + (len(text[head_start:i]) - len(text[head_start:i].lstrip()))
            name = re.sub(r"\s+", " ", text[head_start:i]).strip()
            stack.append((kind, lines_before[first] + 1, name))
            head_start = i + 1
        elif ch == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "function":
                    end = lines_before[i] + 1
                    found.append((end - start + 1, start, name))
            head_start = i + 1
    return found


def short_name(signature):
    m = re.search(r"([~\w:]+(?:operator\S*)?)\s*\(", signature)
    return m.group(1) if m else signature[:60]


def long_functions(root, limit):
    found = []
    for folder in SOURCE_FOLDERS:
        for path in sorted((pathlib.Path(root) / folder).rglob("*")):
            if path.suffix in SUFFIXES and path.is_file():
                for length, line, signature in functions(path):
                    if length > limit:
                        found.append((length, f"{path.relative_to(root)}:{line}", short_name(signature)))
    for folder in PYTHON_FOLDERS:
        for path in sorted((pathlib.Path(root) / folder).rglob("*.py")):
            for length, line, name in python_functions(path):
                if length > limit:
                    found.append((length, f"{path.relative_to(root)}:{line}", name))
    return sorted(found, reverse=True)


def self_test():
    """A function of 61 lines (with a lambda, a string holding braces and a comment holding one)
    is found with its length; one of 60 lines, a class's short members, a namespace and a
    struct are not."""
    import tempfile
    body = lambda n: "".join(f"  x += {k};\n" for k in range(n))
    source = (
        "#include <string>\n#define WIDE(x) { x }\nnamespace demo {\n"
        "struct Shape {\n  int area() const { return 1; }\n};\n"
        "int long_one(int x) {\n  auto f = [&](int y) {\n    return y + 1;\n  };\n"
        "  std::string s = \"}{\"; // }\n" + body(61 - 7) + "  return f(x);\n}\n"
        "int just_60(int x) {\n" + body(58) + "}\n"
        "} // namespace demo\n")
    python = ("import os\n\n\n@staticmethod\ndef long_py(x):\n" + "".join(f"    x += {k}\n" for k in range(60))
              + "\n\ndef short_py(x):\n" + "".join(f"    x += {k}\n" for k in range(58)) + "    return x\n")
    with tempfile.TemporaryDirectory() as root:
        (pathlib.Path(root) / "sim").mkdir()
        (pathlib.Path(root) / "sim" / "demo.cpp").write_text(source)
        (pathlib.Path(root) / "scripts").mkdir()
        (pathlib.Path(root) / "scripts" / "demo.py").write_text(python)
        found = long_functions(root, 60)
    expected = [(61, "sim/demo.cpp:7", "long_one"), (61, "scripts/demo.py:5", "long_py")]
    if found != expected:
        print(f"self-test failed: found {found}, expected {expected}", file=sys.stderr)
        return 1
    print("self-test: the scanner finds the 61-line functions (C++ and Python) and only them")
    return 0


def main(argv):
    limit = 60
    args = list(argv)
    if args == ["--self-test"]:
        return self_test()
    if "--max" in args:
        k = args.index("--max")
        limit = int(args[k + 1])
        del args[k:k + 2]
    root = pathlib.Path(args[0] if args else pathlib.Path(__file__).resolve().parents[2])
    long_ones = long_functions(root, limit)
    for length, where, name in long_ones:
        print(f"{length:5d}  {where}  {name}")
    if long_ones:
        print(f"{len(long_ones)} function(s) over {limit} lines", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
