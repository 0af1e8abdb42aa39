"""Outputs: checked before any work, ``-`` for stdout, devices/FIFOs written in place,
symlinks written through, write failures a one-line message and exit 5, no temporary files left."""

from __future__ import annotations

import errno
import json
import os
import pty
import stat
import subprocess
import threading

import pytest
from hostile_support import GRID, ROOT, capped, environment, tlplan_command, write

from tlplan.errors import OutputError
from tlplan.report import output


@pytest.fixture
def problem(tmp_path):
    return write(tmp_path / "p.yaml", GRID)


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["-o", "{tmp}/missing/plan.json"], "the folder {tmp}/missing does not exist"),
        (["-o", "{tmp}/p.yaml/plan.json"], "Not a directory"),
        (["-o", "{tmp}"], "is a directory"),
        (["-o", ""], "an empty file name"),
        (["-o", "{tmp}/a.json", "--geojson", "{tmp}/a.json"], "would both write to"),
        (["-o", "{tmp}/a.json", "--geojson", "{tmp}/link.json"], "would both write to"),
        (["--geojson", "-"], "would both write to stdout"),
        (["-o", "-", "--geojson", "-"], "would both write to stdout"),
        (["--geojson", "{tmp}/missing/x.geojson"], "does not exist"),
    ],
)
def test_solve_refuses_bad_outputs_before_any_work(args, fragment, problem, tmp_path, tlplan):
    (tmp_path / "link.json").symlink_to(tmp_path / "a.json")
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    run = tlplan("solve", problem, *args)
    assert run.code == 5, run.stderr
    assert fragment.replace("{tmp}", str(tmp_path)) in run.stderr
    assert "Traceback" not in run.stderr
    assert not (tmp_path / "a.json").exists()


@pytest.mark.parametrize(
    "command",
    [
        ["sweep-gamma", "{p}", "--gammas", "1", "--csv", "{tmp}/missing/rows.csv"],
        ["sweep-gamma", "{p}", "--gammas", "1", "--plot", "{tmp}"],
        ["sweep-gamma", "{p}", "--gammas", "1", "--csv", "-", "--plot", "-"],
        ["sweep-gamma", "{p}", "--gammas", "1", "--csv", "{tmp}/r", "--plot", "{tmp}/r"],
        ["study", "env-size", "{p}", "--sizes", "6", "--csv", "{tmp}/missing/x.csv"],
        ["study", "random-labels", "{p}", "--seeds", "1", "--plot", ""],
        ["plot", "{p}", "{tmp}/plan.json", "-o", "{tmp}/missing/x.png"],
        ["bench", "--output", "{tmp}/missing/bench.md", "--nodes", "100"],
    ],
)
def test_other_commands_refuse_bad_outputs(command, problem, tmp_path, tlplan):
    write(tmp_path / "plan.json", "{}")
    args = [a.replace("{tmp}", str(tmp_path)).replace("{p}", str(problem)) for a in command]
    run = tlplan(*args)
    assert run.code == 5, run.stderr
    assert "Traceback" not in run.stderr


def test_dash_is_stdout_for_every_output(problem, tmp_path, tlplan):
    run = tlplan("solve", problem, "-q", "-o", "-")
    assert run.code == 0 and json.loads(run.stdout)["status"] == "optimal"
    csv = tlplan("sweep-gamma", problem, "--gammas", "1,2", "--csv", "-", "-q")
    assert csv.code == 0, csv.stderr
    assert "," in csv.stdout.splitlines()[0] and not csv.stdout.startswith("[")  # CSV instead of the JSON rows
    stdin = tlplan("solve", "-", "-q", "-o", "-", input=problem.read_text())
    same = {"stats": json.loads(stdin.stdout)["stats"], "problem": "stdin"}
    assert json.loads(stdin.stdout) == json.loads(run.stdout) | same


def test_png_to_stdout_is_binary(problem, tmp_path, cache):
    plan = tmp_path / "plan.json"
    subprocess.run(tlplan_command("solve", problem, "-q", "-o", plan), env=environment(cache), cwd=ROOT, check=True)
    proc = subprocess.run(
        tlplan_command("plot", problem, plan, "-o", "-"),
        capture_output=True,
        env=environment(cache),
        cwd=ROOT,
        preexec_fn=capped(),
        timeout=120,
    )
    assert proc.returncode == 0
    assert proc.stdout.startswith(b"\x89PNG")


def test_symlink_is_written_through(problem, tmp_path, tlplan):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    run = tlplan("solve", problem, "-q", "-o", link)
    assert run.code == 0, run.stderr
    assert link.is_symlink()
    assert json.loads(target.read_text())["status"] == "optimal"


def test_fifo_is_written_in_place(problem, tmp_path, tlplan):
    fifo = tmp_path / "plan.fifo"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    run = tlplan("solve", problem, "-q", "-o", fifo)
    reader.join(timeout=60)
    assert run.code == 0, run.stderr
    assert stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO was replaced"
    assert json.loads(received[0])["status"] == "optimal"


def test_terminal_is_written_in_place(problem, tmp_path, tlplan):
    master, slave = pty.openpty()
    try:
        link = tmp_path / "tty"
        link.symlink_to(os.ttyname(slave))
        run = tlplan("solve", problem, "-q", "--geojson", link)  # a grid has no GeoJSON: refused after the check
        assert "Traceback" not in run.stderr
        run = tlplan("solve", problem, "-q", "-o", link)
        assert run.code == 0, run.stderr
        assert stat.S_ISCHR(os.stat(link).st_mode)
        assert b"optimal" in os.read(master, 1 << 16)
    finally:
        os.close(master)
        os.close(slave)


def test_closed_stdout_is_exit_5(problem, cache):
    proc = subprocess.run(
        tlplan_command("solve", problem, "-q"),
        stdout=None,
        stderr=subprocess.PIPE,
        text=True,
        env=environment(cache),
        cwd=ROOT,
        preexec_fn=lambda: (capped()(), os.close(1)),
        timeout=120,
    )
    assert proc.returncode == 5, proc.stderr
    assert "cannot write to stdout" in proc.stderr and "Traceback" not in proc.stderr


def test_broken_pipe_is_exit_5(problem, cache):
    proc = subprocess.Popen(
        tlplan_command("solve", problem, "-q"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=environment(cache),
        cwd=ROOT,
        preexec_fn=capped(),
    )
    proc.stdout.close()  # the reader goes away before the plan is written
    stderr = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 5, stderr
    assert "cannot write to stdout" in stderr and "Traceback" not in stderr


def test_full_disk_is_an_output_error_and_leaves_nothing(tmp_path, monkeypatch):
    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(output.os, "write", full)
    target = tmp_path / "plan.json"
    target.write_text("old")
    with pytest.raises(OutputError, match="No space left on device"):
        output.write_atomic(target, "new")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.json"]


@pytest.mark.parametrize("tmpfile", [True, False], ids=["O_TMPFILE", "named temporary"])
def test_interrupted_write_leaves_no_temporary_file(tmpfile, tmp_path, monkeypatch):
    def interrupted(fd, data):
        raise KeyboardInterrupt

    if not tmpfile:
        monkeypatch.delattr(output.os, "O_TMPFILE")
    monkeypatch.setattr(output, "_write_all", interrupted)
    with pytest.raises(KeyboardInterrupt):
        output.write_atomic(tmp_path / "plan.json", "x")
    assert list(tmp_path.iterdir()) == []


def test_read_only_place_is_refused(tmp_path, monkeypatch):
    def read_only(*args, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(output, "_temporary", read_only)
    with pytest.raises(OutputError, match="-o: cannot write in .*Read-only file system"):
        output.check_outputs({"-o": str(tmp_path / "plan.json")})


def test_named_fallback_keeps_the_umask(tmp_path, monkeypatch):
    monkeypatch.delattr(output.os, "O_TMPFILE")
    output.write_atomic(tmp_path / "plan.json", "x")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(os.stat(tmp_path / "plan.json").st_mode) == 0o666 & ~mask
