"""Checks of a command's text output: unit labels, number noise, aligned tables."""

import re

#: A foot unit as a token (ft, kft, ft/s, ft/deg, slug*ft**2), not inside a word ("left").
FOOT_TOKEN = re.compile(r"(?<![A-Za-z])k?ft\b")
#: A metric length unit as a token (m, km, m/s, m/deg, km/s), not inside a word.
METRE_TOKEN = re.compile(r"(?<![A-Za-z])k?m(?=$|[\s/,)\]])")
#: Noise of plain %g formatting: a signed zero, or an exponent of -10 to -29.
NOISE_TOKEN = re.compile(r"(?<![\w.])[+-]0(?![.\w])|e-[12]\d")


def assert_in_units(text: str, system: str) -> None:
    """Every unit printed belongs to ``system`` ("si" or "english")."""
    wrong = FOOT_TOKEN if system == "si" else METRE_TOKEN
    found = [line for line in text.splitlines() if wrong.search(line)]
    assert not found, f"{system} output shows units of the other system: {found}"


def assert_no_noise(text: str) -> None:
    """No +0, -0 or rounding residue such as -3.29e-20."""
    found = [line for line in text.splitlines() if NOISE_TOKEN.search(line)]
    assert not found, f"noise tokens in: {found}"


def table_after(text: str, header_start: str) -> list:
    """The lines of the table whose header line starts (after its indent) with ``header_start``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip().startswith(header_start))
    table = []
    for line in lines[start:]:
        if not line.strip():
            break
        table.append(line)
    return table


def _cells(line: str) -> list:
    """(start, end) of each cell: runs of text without two spaces in a row."""
    return [(m.start(), m.end()) for m in re.finditer(r"\S(?:\S| (?! ))*", line)]


def assert_aligned(table: list, right: tuple, left: tuple = ()) -> None:
    """Cells of the columns ``right`` end, and of ``left`` start, where their header's do."""
    header = _cells(table[0])
    for row in table[1:]:
        cells = _cells(row)
        assert len(cells) == len(header), f"{row!r} has not the columns of {table[0]!r}"
        for j in right:
            assert cells[j][1] == header[j][1], f"column {j} of {row!r} not under {table[0]!r}"
        for j in left:
            assert cells[j][0] == header[j][0], f"column {j} of {row!r} not under {table[0]!r}"
