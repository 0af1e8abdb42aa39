"""Campaign results as a CSV or Parquet file, written as cells finish and read back to resume.

One row per cell, with the columns of :data:`COLUMNS`.  A CSV file gets each row
appended (and flushed) the moment its cell ends, so a killed campaign keeps
every finished row.  Parquet keeps its index at the end of the file, so a
Parquet file is rewritten whole, atomically, at most every
:data:`PARQUET_EVERY_S` seconds and when the campaign stops: a kill loses at
most those seconds, and the file is always readable.
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
import time
from pathlib import Path

from tlplan.errors import MissingDependencyError, OutputError, TlplanError
from tlplan.report.output import write_atomic

#: Column -> type ("str", "float", "int"); the order of the file's columns.
COLUMNS: dict[str, str] = {
    "problem": "str",
    "heuristic": "str",
    "engine": "str",
    "gamma": "float",
    "lambda": "float",
    "seed": "int",
    "states": "int",
    "status": "str",
    "cost": "float",
    "travel": "float",
    "penalty": "float",
    "expanded": "int",
    "pushed": "int",
    "runtime_s": "float",
    "precompute_s": "float",
    "load_s": "float",
    "worker": "str",
    "error": "str",
}
#: The columns that name a cell; a rerun skips the cells whose key is recorded.
KEY_COLUMNS = ("problem", "heuristic", "engine", "gamma", "lambda", "seed")
#: How often a Parquet results file is rewritten while a campaign runs.
PARQUET_EVERY_S = 5.0
FORMATS = {".csv": "csv", ".parquet": "parquet", ".pq": "parquet"}


class ResultsFileError(TlplanError):
    """A results file tlplan cannot resume from or write (unknown extension, other columns)."""


def row_key(row: dict) -> tuple:
    """The cell a row belongs to, with values normalised as they read back from a file."""
    return tuple(_typed(name, row.get(name)) for name in KEY_COLUMNS)


def results_format(path: Path) -> str:
    """``"csv"`` or ``"parquet"`` from the file's extension."""
    fmt = FORMATS.get(Path(path).suffix.lower())
    if fmt is None:
        raise ResultsFileError(f"{path}: the results file must end in .csv or .parquet")
    return fmt


def _typed(name: str, value):
    """A cell value as its column's Python type (None for empty)."""
    if value is None or value == "" or (isinstance(value, float) and math.isnan(value)):
        return None
    kind = COLUMNS[name]
    if kind == "float":
        return float(value)
    if kind == "int":
        return int(float(value))
    return str(value)


def read_rows(path: Path) -> list[dict]:
    """The rows already in a results file ([] if it does not exist).

    Raises
    ------
    ResultsFileError
        The file has other columns, or cannot be read as its format.
    """
    path = Path(path)
    fmt = results_format(path)
    if not path.exists():
        return []
    try:
        rows = _read_parquet(path) if fmt == "parquet" else _read_csv(path)
    except (OSError, UnicodeDecodeError, csv.Error, ValueError) as err:
        raise ResultsFileError(f"{path}: cannot resume from this file: {err}") from err
    return [{name: _typed(name, row.get(name)) for name in COLUMNS} for row in rows]


def _read_csv(path: Path) -> list[dict]:
    text = path.read_text(encoding="utf-8")
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]  # a row cut short by a kill: that cell runs again
    reader = csv.DictReader(io.StringIO(text))
    _check_columns(path, list(reader.fieldnames or COLUMNS))
    return list(reader)


def _read_parquet(path: Path) -> list[dict]:
    pq = _pyarrow_parquet()
    try:
        table = pq.read_table(path)
    except Exception as err:  # pyarrow raises its own ArrowInvalid and OSError subclasses
        raise ValueError(str(err)) from err
    _check_columns(path, table.column_names)
    return table.to_pylist()


def _check_columns(path: Path, names: list[str]) -> None:
    if list(names) != list(COLUMNS):
        raise ResultsFileError(
            f"{path}: its columns ({', '.join(names)}) are not those of tlplan batch; write to another file"
        )


def _pyarrow_parquet():
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise MissingDependencyError(
            "Parquet output needs pyarrow: pip install 'tlplan[batch]' (or write a .csv file)"
        ) from None
    return pq


class ResultsFile:
    """The results file of one campaign run: the rows kept from before, then each new row.

    Parameters
    ----------
    path : Path
    kept : list of dict
        Rows already recorded that stay in the file (those of cells not run again).
    """

    def __init__(self, path: Path, kept: list[dict]):
        self.path = Path(path)
        self.format = results_format(self.path)
        self.rows = list(kept)
        self._last_write = 0.0
        self._csv = None
        with self._writing():
            if self.format == "parquet":
                _pyarrow_parquet()
                self._write_parquet()
            else:
                write_atomic(self.path, _csv_text(self.rows, header=True))  # drops retried rows and cut-off lines
                self._csv = open(self.path, "a", encoding="utf-8", newline="")  # noqa: SIM115 - closed in close()

    def add(self, row: dict) -> None:
        """Record one finished cell."""
        self.rows.append(row)
        with self._writing():
            if self._csv is not None:
                self._csv.write(_csv_text([row], header=False))
                self._csv.flush()
            elif time.monotonic() - self._last_write >= PARQUET_EVERY_S:
                self._write_parquet()

    def close(self) -> None:
        """Write what is not yet on disk; safe to call more than once."""
        with self._writing():
            if self._csv is not None:
                self._csv.close()
            elif self.format == "parquet":
                self._write_parquet()

    @contextlib.contextmanager
    def _writing(self):
        try:
            yield
        except (OSError, OutputError) as err:
            reason = err.strerror if isinstance(err, OSError) and err.strerror else err
            raise ResultsFileError(f"{self.path}: cannot write the results: {reason}") from err

    def _write_parquet(self) -> None:
        import pyarrow as pa

        pq = _pyarrow_parquet()
        types = {"str": pa.string(), "float": pa.float64(), "int": pa.int64()}
        schema = pa.schema([(name, types[kind]) for name, kind in COLUMNS.items()])
        table = pa.Table.from_pylist([{name: row.get(name) for name in COLUMNS} for row in self.rows], schema=schema)
        buffer = pa.BufferOutputStream()
        pq.write_table(table, buffer)
        write_atomic(self.path, buffer.getvalue().to_pybytes())
        self._last_write = time.monotonic()


def _csv_text(rows: list[dict], header: bool) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(COLUMNS), lineterminator="\n", extrasaction="ignore")
    if header:
        writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()
