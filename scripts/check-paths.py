#!/usr/bin/env python3
"""Every repository path named in the docs, the README and the code's comments exists.

A path is a token that starts with one of the repository's top-level folders (src/, include/,
docs/, ...). Tokens with a wildcard or a placeholder (*, <, {, ..., NAME.yaml) and paths under a build or
install tree are not checked. Usage: scripts/check-paths.py [ROOT]; exit 1 lists what is missing.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
TOP = ("src", "include", "tests", "docs", "qos", "idl", "scripts", "examples", "bench", "cmake", ".ci")
TOKEN = re.compile(r"(?<![\w./$-])((?:%s)/[\w.+/-]*[\w/])" % "|".join(re.escape(t) for t in TOP))
SKIP_CHARS = set("*<>{}$%")
COMMENT = re.compile(r"//(.*)$|/\*(.*?)\*/|^\s*\*(.*)$|^\s*#(.*)$")


def candidates(path: pathlib.Path):
    text = path.read_text(errors="replace")
    code = path.suffix in (".cpp", ".hpp", ".h", ".c", ".in", ".cmake", ".txt", ".sh", ".py")
    for n, line in enumerate(text.splitlines(), 1):
        if code:
            m = COMMENT.search(line)
            if not m:
                continue
            line = next(g for g in m.groups() if g is not None)
        for tok in TOKEN.findall(line):
            yield n, tok


def exists(tok: str) -> bool:
    tok = tok.rstrip(".")
    if any(c in tok for c in SKIP_CHARS) or "..." in tok:
        return True
    # A placeholder in capitals (examples/scenarios/SCENARIO.yaml) names no file.
    if any(re.fullmatch(r"[A-Z][A-Z_]+(\.(yaml|csv|xml|json))?", part) for part in tok.split("/")):
        return True
    return (root / tok).exists()


files = [root / "README.md", *sorted((root / "docs").rglob("*.md"))]
for d in ("src", "include", "tests", "bench", "examples", "scripts", "cmake", ".ci"):
    files += sorted(p for p in (root / d).rglob("*") if p.is_file() and p.suffix in
                    (".cpp", ".hpp", ".h", ".c", ".in", ".cmake", ".txt", ".sh", ".py", ".md", ""))
files.append(root / "CMakeLists.txt")
missing = []
for f in files:
    if not f.is_file():
        continue
    for n, tok in candidates(f):
        if not exists(tok):
            missing.append(f"{f.relative_to(root)}:{n}: {tok} does not exist")
for m in missing:
    print(m)
if missing:
    print(f"check-paths: {len(missing)} path(s) named but missing", file=sys.stderr)
    sys.exit(1)
print(f"check-paths: every path named in {len(files)} files exists")
