"""The results file: rows as cells finish, read back to resume, CSV and Parquet alike."""

from __future__ import annotations

import pytest

from tlplan.report.rows import COLUMNS, ResultsFile, ResultsFileError, read_rows, row_key


def row(problem="p.yaml", status="optimal", gamma=None, seed=None, **values):
    base = dict.fromkeys(COLUMNS) | {"problem": problem, "heuristic": "paper" if gamma is not None else "zero"}
    return base | {"engine": "kernel", "gamma": gamma, "lambda": 1.0, "seed": seed, "status": status} | values


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_rows_read_back_with_their_types(tmp_path, suffix):
    path = tmp_path / f"results{suffix}"
    rows = [row(cost=12.5, expanded=40, states=64, worker="w1"), row(gamma=4.0, seed=3, status="error", error="x, y")]
    results = ResultsFile(path, [])
    for r in rows:
        results.add(r)
    results.close()
    assert read_rows(path) == rows
    assert [row_key(r) for r in read_rows(path)] == [("p.yaml", "zero", "kernel", None, 1.0, None)] + [
        ("p.yaml", "paper", "kernel", 4.0, 1.0, 3)
    ]


def test_csv_rows_are_on_disk_as_each_cell_finishes(tmp_path):
    path = tmp_path / "results.csv"
    results = ResultsFile(path, [row("a.yaml")])
    results.add(row("b.yaml"))
    assert [r["problem"] for r in read_rows(path)] == ["a.yaml", "b.yaml"]  # before close()
    results.close()


def test_a_row_cut_short_by_a_kill_is_dropped(tmp_path):
    path = tmp_path / "results.csv"
    results = ResultsFile(path, [row("a.yaml"), row("b.yaml")])
    results.close()
    path.write_text(path.read_text()[:-10])
    assert [r["problem"] for r in read_rows(path)] == ["a.yaml"]
    ResultsFile(path, read_rows(path)).close()  # reopening rewrites the file without the partial line
    assert path.read_text().endswith("\n") and path.read_text().count("\n") == 2


def test_a_file_with_other_columns_is_refused(tmp_path):
    path = tmp_path / "results.csv"
    path.write_text("problem,cost\nx,1\n")
    with pytest.raises(ResultsFileError, match="not those of tlplan batch"):
        read_rows(path)
    with pytest.raises(ResultsFileError, match=r"must end in \.csv or \.parquet"):
        read_rows(tmp_path / "results.txt")
    (tmp_path / "bad.parquet").write_bytes(b"not parquet")
    with pytest.raises(ResultsFileError, match="cannot resume"):
        read_rows(tmp_path / "bad.parquet")


def test_a_results_file_that_cannot_be_written_is_an_error(tmp_path):
    with pytest.raises(ResultsFileError, match="cannot write the results"):
        ResultsFile(tmp_path / "no-such-folder" / "results.csv", [])
