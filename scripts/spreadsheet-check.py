#!/usr/bin/env python3
"""Round trip of a results folder's CSV files through LibreOffice Calc (a check by hand; not in
CI, LibreOffice is large): each file opened as a spreadsheet with Calc's CSV import
(`soffice --headless --convert-to ods`), then saved back to CSV at full precision. Fails unless
every number-looking cell was read as a number (no number taken for text, no text taken for a
number or a date), the file keeps its rows and columns, and every cell reads back the same
(text exactly; numbers within the 15 significant digits Calc writes). The import detects
special numbers (dates, times, percentages), as Excel does, so a `1/2` taken for a date fails.

    python3 scripts/spreadsheet-check.py results
"""
import csv
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

NUMBER = re.compile(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
# Calc's CSV import as strict as a spreadsheet gets: comma, double quote, UTF-8, from line 1,
# special numbers (dates, times, percentages) detected, as Excel does
IMPORT = "CSV:44,34,76,1,,0,false,true"
# its export: comma, double quote, UTF-8, full precision (not "as shown"), every sheet
EXPORT = "csv:Text - txt - csv (StarCalc):44,34,76,1,,0,false,true,false,false,false,-1"


def soffice(*args, cwd):
    subprocess.run(["soffice", "--headless", *args], cwd=cwd, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def cell_types(ods):
    """(number cells, text cells) of the sheet, as Calc typed them."""
    xml = zipfile.ZipFile(ods).read("content.xml").decode()
    numbers = 0
    for tag in re.findall(r'<table:table-cell [^>]*office:value-type="float"[^>]*>', xml):
        repeated = re.search(r'table:number-columns-repeated="(\d+)"', tag)  # equal neighbours
        numbers += int(repeated.group(1)) if repeated else 1
    texts = re.findall(r'office:value-type="string"[^>]*>(?:<[^>]*>)*?<text:p>([^<]*)</text:p>', xml)
    return numbers, texts


def same(a, b):
    if a == b:
        return True
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    return abs(x - y) <= 1e-14 * max(abs(x), abs(y))


def check(path, work):
    problems = []
    original = list(csv.reader(path.open(encoding="utf-8")))
    expected_numbers = sum(bool(NUMBER.fullmatch(c)) for row in original for c in row)
    numbers, texts = cell_types(work / (path.stem + ".ods"))
    if numbers != expected_numbers:
        problems.append(f"{numbers} cells read as numbers, {expected_numbers} look like numbers")
    problems += [f"text that looks like a number: {t!r}" for t in texts if NUMBER.fullmatch(t)][:3]
    back = list(csv.reader((work / "back" / f"{path.stem}-{path.stem}.csv").open(encoding="utf-8")))
    if len(back) != len(original):
        problems.append(f"{len(back)} rows back of {len(original)}")
    for i, (a, b) in enumerate(zip(original, back)):
        b = b + [""] * (len(a) - len(b))
        problems += [f"row {i + 1}: {x!r} read back as {y!r}" for x, y in zip(a, b) if not same(x, y)][:3]
    return problems


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: spreadsheet-check.py RESULTS_DIR")
    if not shutil.which("soffice"):
        sys.exit("spreadsheet-check: soffice not found (apt-get install -y libreoffice-calc-nogui)")
    files = sorted(Path(sys.argv[1]).glob("*.csv"))
    if not files:
        sys.exit(f"spreadsheet-check: no CSV files in {sys.argv[1]}")
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for f in files:
            shutil.copy(f, work)
        soffice(f"--infilter={IMPORT}", "--convert-to", "ods", *[f.name for f in files], cwd=work)
        (work / "back").mkdir()
        for f in files:
            soffice("--convert-to", EXPORT, "--outdir", "back", f.stem + ".ods", cwd=work)
        for f in files:
            problems = check(f, work)
            failed += bool(problems)
            print(f"{f.name}: {'; '.join(problems) if problems else 'round trip clean'}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
