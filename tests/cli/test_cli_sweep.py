"""``tlplan sweep-gamma`` and ``tlplan study`` end to end."""

from __future__ import annotations

from cli_support import PROBLEMS, write

from tlplan.settings import ROW_KEYS

TINY = """\
name: tiny
environment:
  grid: {size: [6, 6]}
  random_labels: {seed: 2, counts: {a: [1, 2], b: 1}}
  start: [0, 0]
formula: "F a & F b"
"""


def test_sweep_gamma_prints_json_rows_and_writes_csv_and_plot(tlplan, tmp_path):
    csv_file, png = tmp_path / "sweep.csv", tmp_path / "sweep.png"
    run = tlplan(
        "sweep-gamma", PROBLEMS / "grid20-relax.yaml", "--gammas", "0,5:15:5", "--csv", csv_file, "--plot", png
    )
    assert run.code == 0, run.stderr
    rows = run.json()
    assert [r["gamma"] for r in rows] == [None, 0, 5, 10, 15]
    assert all(tuple(r) == ROW_KEYS for r in rows)
    h0 = rows[0]["cost"]
    assert all(r["rel_error"] == (r["cost"] - h0) / h0 for r in rows)
    assert csv_file.read_text().count("\n") == 6
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_sweep_gamma_bad_list_exits_2(tlplan, tmp_path):
    run = tlplan("sweep-gamma", PROBLEMS / "grid20.yaml", "--gammas", "0,x")
    assert run.code == 2
    assert run.stdout == "" and "--gammas: expected a number" in run.stderr and "Traceback" not in run.stderr
    run = tlplan("sweep-gamma", PROBLEMS / "grid20.yaml", "--gammas", "0,1", "--plot", tmp_path / "fig.bmp")
    assert run.code == 2 and run.stdout == "" and "name it .png, .pdf or .svg" in run.stderr


def test_sweep_gamma_infeasible_exits_3(tlplan, tmp_path):
    problem = write(tmp_path / "inf.yaml", TINY.replace('"F a & F b"', '"F a & F z"'))
    run = tlplan("sweep-gamma", problem, "--gammas", "1,2", "-q")
    assert run.code == 3
    assert [r["status"] for r in run.json()] == ["infeasible"]


def test_study_env_size_and_random_labels(tlplan, tmp_path):
    problem = write(tmp_path / "tiny.yaml", TINY)
    run = tlplan("study", "env-size", problem, "--sizes", "4,6", "--plot", tmp_path / "size.png", "-q")
    assert run.code == 0, run.stderr
    assert [(r["states"], r["heuristic"]) for r in run.json()] == [
        (16, "zero"),
        (16, "paper"),
        (36, "zero"),
        (36, "paper"),
    ]
    assert (tmp_path / "size.png").stat().st_size > 0
    run = tlplan("study", "random-labels", problem, "--seeds", "1:3:1", "-q")
    assert run.code == 0, run.stderr
    assert [r["variant"] for r in run.json()] == [1, 1, 2, 2, 3, 3]
    run = tlplan("study", "random-labels", PROBLEMS / "supermarket.yaml", "--seeds", "1")
    assert run.code == 2 and "random_labels" in run.stderr


def test_workers_give_the_rows_of_the_in_process_run(tlplan, tmp_path):
    def stable(rows):
        return [{k: v for k, v in r.items() if k != "runtime_s"} for r in rows]

    sweep = ("sweep-gamma", PROBLEMS / "grid20-relax.yaml", "--gammas", "0,15", "-q")
    here, there = tlplan(*sweep), tlplan(*sweep, "--workers", "2")
    assert here.code == there.code == 0, there.stderr
    assert stable(there.json()) == stable(here.json())
    problem = write(tmp_path / "tiny.yaml", TINY)
    study = ("study", "random-labels", problem, "--seeds", "1:3:1", "-q")
    here, there = tlplan(*study), tlplan(*study, "--workers", "2")
    assert here.code == there.code == 0, there.stderr
    assert stable(there.json()) == stable(here.json()) and [r["variant"] for r in here.json()] == [1, 1, 2, 2, 3, 3]
