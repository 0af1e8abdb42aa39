"""``tlplan warmup`` end to end, in a cache of its own, with stderr on a terminal."""

from __future__ import annotations

import json
import os
import pty
import select
import subprocess
import sys
import time

from cli_support import PROBLEMS, ROOT


def on_terminal(args, env, timeout: float = 300) -> tuple[int, str, str]:
    """Run ``tlplan ARGS`` with stderr on a pseudo-terminal; exit code, stdout, stderr."""
    master, slave = pty.openpty()
    proc = subprocess.Popen(
        [sys.executable, "-m", "tlplan.cli", *map(str, args)],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=slave,
        cwd=ROOT,
        env=env,
    )
    os.close(slave)
    seen, deadline = b"", time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([master], [], [], 1.0)
        if not ready:
            if proc.poll() is not None:
                break
            continue
        try:
            data = os.read(master, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        seen += data
    os.close(master)
    stdout = proc.communicate(timeout=max(1.0, deadline - time.monotonic()))[0]
    return proc.returncode, stdout.decode(), seen.decode(errors="replace")


def test_warmup_compiles_once_and_later_runs_do_not(tmp_path):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path))
    env.pop("NUMBA_CACHE_DIR", None)
    check = subprocess.run(
        [sys.executable, "-m", "tlplan.cli", "warmup", "--check"], capture_output=True, text=True, cwd=ROOT, env=env
    )
    assert check.returncode == 1, check.stderr
    report = json.loads(check.stdout)
    assert report["cache_dir"] == str(tmp_path / "tlplan" / "numba")
    assert not any(part["cached"] for part in report["parts"].values())

    code, stdout, stderr = on_terminal(["warmup"], env)
    assert code == 0, stderr
    assert "compiling the search kernel, once" in stderr and "Traceback" not in stderr
    parts = json.loads(stdout)["parts"]
    assert set(parts) == {"kernel", "dijkstra", "dimacs"} and all(part["compiled"] for part in parts.values())

    again = subprocess.run(
        [sys.executable, "-m", "tlplan.cli", "warmup", "--check", "-q"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
    )
    assert again.returncode == 0 and all(part["cached"] for part in json.loads(again.stdout)["parts"].values())
    code, stdout, stderr = on_terminal(["solve", PROBLEMS / "supermarket.yaml", "--engine", "kernel"], env)
    assert code == 0 and "compiling" not in stderr
    assert json.loads(stdout)["stats"]["engine"] == "kernel"
