"""Numbers read from the text records of a run (dumps, the coupling and drive records, logs,
OpenFOAM fields).

A value that is not a number, or not a finite one, stops the reader with a message that names
the file, the line (from 1) and the column, instead of being averaged into q or a profile.
Tables are parsed by numpy in one call and checked with np.isfinite; the line-by-line scan that
names the bad value runs only when that check fails, so reading stays as fast as before."""
import math

import numpy as np


class RecordError(ValueError):
    """A malformed or non-finite number; the message names the file, the line and the column."""


def number(path, line, where, text, finite=True):
    """float(text), or RecordError naming `path`, `line` and `where` (a column, a key) when it
    is not a number (with `finite`, not a finite one)."""
    try:
        value = float(text)
    except ValueError:
        raise RecordError(f"{path}: line {line}, {where}: {text!r} is not a number") from None
    if finite and not math.isfinite(value):
        raise RecordError(f"{path}: line {line}, {where}: {text}, expected a finite number: "
                          f"the run that wrote it went wrong there (see its log); run it again")
    return value


def table(path, rows, names, lines, header="the header", finite=True):
    """Rows of whitespace-separated numbers as a (len(rows), len(names)) array.

    rows: the text of each row; names: the columns' names; lines: the line number of each row;
    header: what names the columns, for the message about a row with another count; finite:
    whether nan and inf are refused."""
    try:
        data = np.array(" ".join(rows).split(), dtype=float)
    except ValueError:
        data = None
    if (data is not None and data.size == len(rows) * len(names)
            and (not finite or np.isfinite(data).all())):
        return data.reshape(len(rows), len(names))
    out = []
    for line, row in zip(lines, rows):      # name the first bad line and value
        values = row.split()
        if len(values) != len(names):
            raise RecordError(f"{path}: line {line}: {len(values)} values "
                              f"{row.strip()[:60]!r}, {header} names {len(names)} columns")
        out.append([number(path, line, f"column {name}", v, finite)
                    for name, v in zip(names, values)])
    return np.array(out, dtype=float).reshape(len(rows), len(names))
