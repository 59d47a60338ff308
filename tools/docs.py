#!/usr/bin/env python3
"""Numbers in the docs come from the commands that measure them.

Hand-written pages (README.md and Documentation~/*.md, except the pages a command writes whole)
may hold a number in two ways only:
- a measured number sits in a span, `<!--m:SOURCE-->7.89<!--/m-->`, whose SOURCE names where the
  value lives: `ALIAS:dotted.key:format` for a JSON file a command writes (ALIASES below; the
  format is Python's, optionally after a scale, `*100,.2f` for metres in cm),
  `table:PAGE:CELL|CELL:COLUMN` for a table cell of a page a command writes whole (GENERATED), or
  `code:PATH:NAME` for a constant in the code (the number assigned to NAME in PATH);
- any other number (a format's byte count, a version, a command's setting, a count that follows
  from the design) stands on a line listed in tools/docs-ledger.txt, reviewed once as "not a
  measurement".
`python3 tools/docs.py` rewrites every span from its source (`make docs`); `--check` (run by
`make test`) fails on a span whose text is not its source's value (a stale measurement), on a
number outside spans on a line the ledger does not list, and on a ledger line no longer on its page.
Pages a command writes whole (GENERATED) must name that command in their first lines.
`--ledger` prints the ledger lines the pages need now, for review.
"""
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "Packages" / "com.geopose.avatar"
DOCS = PKG / "Documentation~"
LEDGER = ROOT / "tools" / "docs-ledger.txt"

# JSON files commands write and commit, by the short name spans use.
ALIASES = {
    "people": (DOCS / "evaluation" / "report-people.json", "make evaluate"),
    "trials": (DOCS / "evaluation" / "report-trials-strict.json", "make evaluate"),
    "cross": (DOCS / "evaluation" / "report-cross-dataset.json", "make cross-dataset"),
    "heldout": (DOCS / "evaluation" / "report-heldout.json", "make evaluate"),
    "paper": (DOCS / "evaluation" / "report-paper.json", "make evaluate"),
    "replay": (PKG / "Tests" / "Data~" / "replay-truth.json", "make ship"),
    "bounds": (PKG / "Tests" / "Data~" / "avatar-bounds.json", "hand-set bounds the tests assert"),
    "driver": (DOCS / "evaluation" / "driver-report.json", "make driver-report"),
    "cp": (DOCS / "evaluation" / "controller-prior.json", "make controller-prior"),
    "reach": (DOCS / "evaluation" / "stance-reach.json", "make stance-reach"),
}

# Pages written whole by a command; each names it at its top.
GENERATED = {
    "benchmarks.md": "dotnet run --project dotnet/GeoPose.Benchmarks",   # make bench
    "benchmarks-mono.md": "make bench-mono",
    "benchmarks-driver.md": "dotnet run --project dotnet/GeoPose.Benchmarks",   # make bench-driver
}


def pages():
    out = [ROOT / "README.md"] + sorted(DOCS.glob("*.md"))
    return [p for p in out if p.name not in GENERATED]


SPAN = re.compile(r"<!--m:([^>]*?)-->(.*?)<!--/m-->")
NUMBER = re.compile(r"(?<![\w.])[-+]?\d[\d,]*(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])")
FENCE = re.compile(r"^\s*```")


def _dig(doc, dotted, where):
    v = doc
    for part in dotted.split("."):
        if isinstance(v, list):
            v = v[int(part)]
        elif isinstance(v, dict) and part in v:
            v = v[part]
        else:
            raise KeyError(f"{where}: no '{part}' in {dotted}")
    return v


_cache = {}


def value(source: str) -> str:
    """The text a span of this source must hold."""
    kind, _, rest = source.partition(":")
    if kind == "code":
        path, _, name = rest.rpartition(":")
        text = (ROOT / path).read_text()
        m = re.search(r"\b" + re.escape(name) + r"\s*[:=]\s*(?:[\w<>\[\], ]+\s)?\(?\s*([-+]?\d[\d_]*(?:\.\d+)?(?:[eE][-+]?\d+)?)", text)
        if not m:
            raise KeyError(f"{path}: no number assigned to {name}")
        return m.group(1).replace("_", "")
    if kind == "table":
        page, key, col = rest.split(":")
        return _cell(DOCS / page, key.split("|"), int(col))
    if kind not in ALIASES:
        raise KeyError(f"unknown source '{kind}' (one of code, {', '.join(ALIASES)})")
    key, _, fmt = rest.rpartition(":")
    if not key:
        key, fmt = rest, ""
    path = ALIASES[kind][0]
    if path not in _cache:
        _cache[path] = json.loads(path.read_text())
    v = _dig(_cache[path], key, path.name)
    if fmt.startswith("*"):                        # "*100,.2f": scaled (metres to cm, fractions to %)
        scale, _, fmt = fmt[1:].partition(",")
        v = float(v) * float(scale)
    if fmt == ",":
        return f"{int(v):,}"
    return format(v, fmt) if fmt else str(v)


def _cell(page: Path, key: list, col: int) -> str:
    """Cell `col` (1-based) of the first table row of a generated page whose leading cells are `key`."""
    for line in page.read_text().splitlines():
        if line.startswith("|"):
            cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
            if cells[:len(key)] == key:
                return cells[col - 1]
    raise KeyError(f"{page.name}: no table row starting {' | '.join(key)}")


def scan(page: Path):
    """(spans [(line, source, text)], unsourced lines [(line no, text)])."""
    spans, loose = [], []
    fenced = False
    for i, line in enumerate(page.read_text().splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        for m in SPAN.finditer(line):
            spans.append((i, m.group(1), m.group(2)))
        rest = SPAN.sub("", line)
        rest = re.sub(r"`[^`]*`", "", rest)               # code: names, commands, flags
        rest = re.sub(r"\]\([^)]*\)", "]", rest)           # link targets
        rest = re.sub(r"<!--.*?-->", "", rest)
        if not fenced and NUMBER.search(rest):
            # the ledger keys a line by its text with each span's value left out, so that `make
            # docs` rewriting a measurement does not unlist the line around it
            loose.append((i, SPAN.sub(lambda m: "<!--m:" + m.group(1) + "-->", line).strip()))
    return spans, loose


def ledger():
    out = {}
    if LEDGER.exists():
        for n, line in enumerate(LEDGER.read_text().splitlines(), 1):
            if not line.strip() or line.startswith("#"):
                continue
            page, sep, text = line.partition("\t")
            if not sep:
                raise SystemExit(f"{LEDGER}:{n}: not 'page<TAB>line'")
            out.setdefault(page, []).append((n, text))
    return out


def rel(p: Path) -> str:
    return str(p.relative_to(ROOT))


def check() -> list:
    problems = []
    led = ledger()
    for page in pages():
        spans, loose = scan(page)
        for i, source, text in spans:
            try:
                want = value(source)
            except (KeyError, ValueError, IndexError, OSError) as e:
                problems.append(f"{rel(page)}:{i}: span source '{source}': {e}")
                continue
            if text != want:
                problems.append(f"{rel(page)}:{i}: '{text}' is stale: {source} is now '{want}' (run `make docs`)")
        allowed = {t for _, t in led.get(rel(page), [])}
        for i, text in loose:
            if text not in allowed:
                problems.append(f"{rel(page)}:{i}: a number outside a measured span on a line the ledger does not "
                                f"list: '{text[:120]}'")
        present = {t for _, t in loose}
        for n, t in led.get(rel(page), []):
            if t not in present:
                problems.append(f"{rel(LEDGER)}:{n}: no longer on {rel(page)}: '{t[:120]}'")
    known = {rel(p) for p in pages()}
    for page in led:
        if page not in known:
            problems.append(f"{rel(LEDGER)}: {page} is not a checked page")
    for name, command in GENERATED.items():
        p = DOCS / name
        if p.exists() and command not in "\n".join(p.read_text().splitlines()[:4]):
            problems.append(f"{rel(p)}: a page `{command}` writes must name it in its first lines")
    return problems


def regenerate() -> int:
    changed = 0
    for page in pages():
        text = page.read_text()
        new = SPAN.sub(lambda m: f"<!--m:{m.group(1)}-->{value(m.group(1))}<!--/m-->", text)
        if new != text:
            page.write_text(new)
            changed += 1
            print(f"updated {rel(page)}")
    return changed


def main(argv):
    if "--check" in argv:
        problems = check()
        for p in problems:
            print(p, file=sys.stderr)
        print(f"docs: {len(problems)} problem(s) on {len(pages())} pages", file=sys.stderr)
        return 1 if problems else 0
    if "--ledger" in argv:
        for page in pages():
            for _, text in scan(page)[1]:
                print(f"{rel(page)}\t{text}")
        return 0
    regenerate()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
