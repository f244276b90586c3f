"""Read LAMMPS/LIGGGHTS text dumps ('dump custom'), frame by frame, with clear messages for
broken files: a value that is not a finite number is refused with its line and column
(records.py)."""
import numpy as np

from . import records


class DumpError(records.RecordError):
    """A dump that cannot be read; the message names the file, the line and what is wrong."""


class TruncatedDump(DumpError):
    """The file ends inside a frame (a run still writing, or stopped while writing)."""

    def __init__(self, message, frame, step):
        super().__init__(message)
        self.frame = frame      # index of the incomplete frame
        self.step = step        # its timestep (None if not read)


def iter_frames(path, sort_by_id=False, finite=True):
    """Frames of a text dump as (timestep, {column: array}), read one at a time.

    Raises DumpError for a malformed file (with `finite`, also for a value that is nan or inf)
    and TruncatedDump when it ends inside a frame, its last line included (the frames before it
    have been yielded)."""
    path = str(path)
    with open(path) as f:
        lineno = 0
        frame = 0

        def line(step, what):
            nonlocal lineno
            text = f.readline()
            lineno += 1
            if not text:
                raise TruncatedDump(f"{path}: ends inside frame {frame} (timestep "
                                    f"{step if step is not None else '?'}): no {what}",
                                    frame, step)
            return text

        def expect(step, item):
            text = line(step, f"'ITEM: {item}' line")
            if not text.startswith("ITEM: " + item):
                raise DumpError(f"{path}: line {lineno}: expected 'ITEM: {item}', found "
                                f"{text.strip()[:60]!r}")
            return text

        while True:
            text = f.readline()
            lineno += 1
            if not text:
                return
            if not text.strip():
                continue
            if not text.startswith("ITEM: TIMESTEP"):
                raise DumpError(f"{path}: line {lineno}: expected 'ITEM: TIMESTEP', found "
                                f"{text.strip()[:60]!r}")
            step = _integer(path, lineno + 1, line(None, "timestep"))
            expect(step, "NUMBER OF ATOMS")
            natoms = _integer(path, lineno + 1, line(step, "number of atoms"))
            if natoms < 0:
                raise DumpError(f"{path}: line {lineno}: {natoms} atoms, expected a count >= 0")
            expect(step, "BOX BOUNDS")
            for _ in range(3):
                line(step, "box bounds")
            cols = expect(step, "ATOMS").split()[2:]
            first = lineno + 1
            rows = []
            for k in range(natoms):
                text = f.readline()
                lineno += 1
                if not text:
                    raise TruncatedDump(f"{path}: ends inside frame {frame} (timestep {step}): "
                                        f"{k} of {natoms} atom lines", frame, step)
                if text.startswith("ITEM:"):
                    raise DumpError(f"{path}: line {lineno}: frame {frame} (timestep {step}) "
                                    f"has {k} of {natoms} atom lines")
                rows.append(text)
            if rows and not rows[-1].endswith("\n"):   # cut while written: its last number too
                raise TruncatedDump(f"{path}: ends inside frame {frame} (timestep {step}): "
                                    f"{natoms - 1} of {natoms} atom lines", frame, step)
            try:
                data = records.table(path, rows, cols, range(first, first + natoms),
                                     header="the ATOMS line", finite=finite)
            except records.RecordError as err:
                raise DumpError(str(err)) from None
            if sort_by_id and "id" in cols:
                data = data[np.argsort(data[:, cols.index("id")])]
            yield step, {c: data[:, j] for j, c in enumerate(cols)}
            frame += 1


def read_dump(path, finite=True):
    """All frames of a text dump, as a list of (timestep, {column: array}) with atoms sorted by id
    (`finite`: see iter_frames)."""
    return list(iter_frames(path, sort_by_id=True, finite=finite))


def _integer(path, lineno, text):
    try:
        return int(text)
    except ValueError:
        raise DumpError(f"{path}: line {lineno}: expected an integer, found "
                        f"{text.strip()[:60]!r}") from None
