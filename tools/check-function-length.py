#!/usr/bin/env python3
"""Lists the functions of lib/ and tools/ longer than a limit (60 lines from signature to closing brace).

A long function mixes several steps; a reader has to hold them all at once to change one. The scan is a
brace-depth walk over clang-formatted code, not a parser: a body starts at a line ending in `{` at
namespace or class depth, lambdas and local classes inside count toward their enclosing function.
Functions named in the allow-list (file:function, one a line) are reported but do not fail the check;
the list must only shrink.

Usage: check-function-length.py SOURCE_DIR [--max N] [--allowlist FILE]
Exits 1 when a function not on the allow-list is longer than the limit, or an allow-list entry is stale.
"""
import argparse
import pathlib
import re
import sys

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
SCOPE_KEYWORDS = re.compile(r"^\s*(template\s*<.*>\s*)?(export\s+)?(namespace|class|struct|union|enum)\b")
EXTERN_BLOCK = re.compile(r'^\s*extern\s+"C(\+\+)?"\s*\{')


def strip_literals(text):
    """Blanks comments, string and character literals (keeping newlines) so braces in them do not count."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join("\n" if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            open_paren = text.find("(", i + 2)
            delimiter = text[i + 2 : open_paren]
            close = text.find(")" + delimiter + '"', open_paren)
            j = n if close < 0 else close + len(delimiter) + 2
            out.append('""' + "".join("\n" if ch == "\n" else " " for ch in text[i + 2 : j - 2]) + "  ")
            i = j
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            # A ' after a digit or letter is a digit separator (1'000) or part of a prefix, not a literal.
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def function_name(signature):
    """The (qualified) name before the parameter list, or None when the signature declares no function."""
    flat = " ".join(signature.split())
    match = re.search(r"(operator\s*(\(\)|[^\s(]+)|[~\w:]+(<[^()]*>)?)\s*\(", flat)
    return match.group(1).replace(" ", "") if match else None


def is_initializer(signature):
    """True when the `{` opens a braced initializer of a variable (`= {`, `kTable{`), not a body."""
    depth = 0
    for k, ch in enumerate(signature):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == "=" and depth == 0:
            before = signature[:k].rstrip()
            after = signature[k + 1 : k + 2]
            if not before.endswith("operator") and after != "=" and before[-1:] not in "=!<>":
                return True
    return "(" not in signature


def long_functions(path, limit):
    """(first line, last line, name) of each function in the file longer than the limit."""
    lines = strip_literals(path.read_text(encoding="utf-8")).split("\n")
    found = []
    # Each open brace at namespace/class depth: "scope" (namespace, class, extern block, initializer) or
    # (first line, name) of a function body; braces inside a body are only counted.
    stack = []
    body_depth = 0  # braces open inside the current function body
    statement_start = 0  # the first line of the statement that is still open at scope depth
    for number, line in enumerate(lines):
        stripped = line.strip()
        if body_depth == 0:
            if stripped.startswith("#") or stripped == "" or re.fullmatch(r"(public|private|protected):", stripped):
                statement_start = number + 1
                continue
            signature = "\n".join(lines[statement_start : number + 1])
        for ch in line:
            if ch == "{":
                if body_depth > 0:
                    body_depth += 1
                    continue
                if SCOPE_KEYWORDS.match(signature) or EXTERN_BLOCK.match(signature) or is_initializer(signature):
                    stack.append("scope")
                else:
                    name = function_name(signature)
                    if name is None:
                        stack.append("scope")
                    else:
                        stack.append((statement_start, name))
                        body_depth = 1
            elif ch == "}":
                if body_depth > 1:
                    body_depth -= 1
                    continue
                if not stack:
                    continue
                opened = stack.pop()
                if body_depth == 1:
                    body_depth = 0
                    first, name = opened
                    if number - first + 1 > limit:
                        found.append((first + 1, number + 1, name))
            elif ch == ";" and body_depth == 0:
                statement_start = number + 1
        if body_depth == 0 and (stripped.endswith("{") or stripped.endswith("}") or stripped.endswith(";")):
            statement_start = number + 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source_dir", type=pathlib.Path)
    parser.add_argument("--max", type=int, default=60)
    parser.add_argument("--allowlist", type=pathlib.Path)
    args = parser.parse_args()

    allowed = set()
    if args.allowlist:
        for entry in args.allowlist.read_text(encoding="utf-8").splitlines():
            entry = entry.split("#", 1)[0].strip()
            if entry:
                allowed.add(entry)

    failures = 0
    seen_allowed = set()
    for top in ("lib", "tools"):
        for path in sorted((args.source_dir / top).rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or not path.is_file():
                continue
            relative = path.relative_to(args.source_dir).as_posix()
            for first, last, name in long_functions(path, args.max):
                key = f"{relative}:{name}"
                length = last - first + 1
                if key in allowed:
                    seen_allowed.add(key)
                    print(f"{relative}:{first}: {name} is {length} lines (allow-listed)")
                else:
                    print(f"{relative}:{first}: {name} is {length} lines")
                    failures += 1
    for stale in sorted(allowed - seen_allowed):
        print(f"{stale}: allow-listed but no longer over {args.max} lines; remove it from the list")
        failures += 1
    if failures:
        print(f"check-function-length: {failures} function(s) over {args.max} lines; split them into helpers",
              file=sys.stderr)
        return 1
    print(f"check-function-length: no function over {args.max} lines outside the allow-list")
    return 0


if __name__ == "__main__":
    sys.exit(main())
