"""What each CLI command does, between parsing its options (``cli.py``) and the library.

Each function returns the process exit status; user mistakes raise
:class:`tlplan.errors.TlplanError`, which ``cli.py`` turns into a message.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from tlplan.settings import EXIT_INVALID, EXIT_OK, STATUS_EXIT


def show_notices(quiet: bool) -> None:
    """On a terminal, print the library's notices (such as a compile about to start) on stderr."""
    if quiet or not sys.stderr.isatty():
        return
    import logging

    from rich.console import Console
    from rich.logging import RichHandler

    logger = logging.getLogger("tlplan")
    logger.addHandler(RichHandler(console=Console(stderr=True), show_time=False, show_level=False, show_path=False))
    logger.setLevel(logging.INFO)


def load(problem_file: Path, lam: float | None, quiet: bool):
    """Load and validate a problem, printing its warnings to stderr (and, later, the map's:
    labels that match nothing, points far from the streets) unless ``quiet``."""
    import warnings

    from tlplan.env.labels import LabelWarning
    from tlplan.problem import load_problem, with_overrides

    if quiet:
        warnings.simplefilter("ignore", LabelWarning)
    problem = with_overrides(load_problem(problem_file), lam=lam)
    if not quiet:
        for warning in problem.warnings:
            print(f"warning: {warning}", file=sys.stderr)
    return problem


def solve_command(
    problem_file: Path,
    *,
    heuristic,
    engine,
    gamma,
    lam,
    time_limit,
    max_expanded,
    memory_limit,
    max_states=None,
    cache_dir,
    output,
    geojson,
    quiet,
) -> int:
    """``tlplan solve``: one problem, one search, the JSON document out.

    The outputs are checked before any work; ``time_limit`` and ``memory_limit``
    cover the whole run, and a limit reached before the search (or an automaton
    larger than ``max_states``) still gives a document with status ``limit``.
    """
    from tlplan.api import peak_rss_mb, search
    from tlplan.errors import LimitError
    from tlplan.guard import RunBudget
    from tlplan.planner import build
    from tlplan.report.output import check_outputs, emit
    from tlplan.report.solution import dumps, limit_document

    check_outputs({"-o": output, "--geojson": geojson}, stdout_default="-o")

    check_outputs({"-o": output, "--geojson": geojson}, stdout_default="-o")
    show_notices(quiet)
    problem = None
    with RunBudget(time_limit, memory_limit) as budget:
        try:
            problem = load(problem_file, lam, quiet)
            planning = build(problem, cache_dir, max_states=max_states)
            if geojson is not None:  # refused before the search, not after it
                from tlplan.report.geojson import check_geographic

                check_geographic(planning.ts)
            limits = budget.search_limits(max_expanded)
            plan = search(planning, heuristic=heuristic, engine=engine, gamma=gamma, limits=limits)
        except LimitError as err:
            name = problem.name if problem is not None else Path(problem_file).stem
            lam_used = problem.lam if problem is not None else lam
            emit(dumps(limit_document(name, err.limit, heuristic, engine, gamma, lam_used, peak_rss_mb())), output)
            if not quiet:
                print(err, file=sys.stderr)
            return STATUS_EXIT["limit"]
    doc = plan.to_dict()
    emit(dumps(doc), output)
    if geojson is not None:
        from tlplan.report.geojson import write_geojson

        write_geojson(planning, doc, geojson)
    if not quiet and sys.stderr is not None and sys.stderr.isatty():
        from tlplan.report.table import print_summary

        print_summary(doc)
    return STATUS_EXIT[plan.status]


def verify_command(problem_file: Path, solution_file: Path, cache_dir, quiet: bool, use_cache: bool = False) -> int:
    """``tlplan verify``: re-check a plan independently of the search; 0 valid, 1 not (2: malformed).

    Unless ``use_cache``, the environment is built from its source files, not
    read from the graph cache ``solve`` used, so a wrong cache cannot vouch for itself.
    """
    from tlplan.api import verify
    from tlplan.errors import SolutionError
    from tlplan.inputs import is_stdin

    if is_stdin(problem_file) and is_stdin(solution_file):
        raise SolutionError("only one of the problem and the solution can be read from stdin (-)")
    problem = load(problem_file, None, quiet=True)
    doc = read_solution(solution_file)
    verdict = verify(problem, doc, cache_dir=cache_dir, use_cache=use_cache, file=str(solution_file))
    if not verdict:
        print(f"invalid: {verdict.reason}", file=sys.stderr)
        return EXIT_INVALID
    if not quiet:
        print(f"valid: {len(doc['trajectory'])} steps, cost {doc['cost']['total']:.10g}", file=sys.stderr)
    return EXIT_OK


def automaton_command(
    formula_text: str, rules: Sequence[str], fmt: str, backend: str = "native", max_states: int | None = None
) -> str:
    """What ``tlplan automaton`` prints: the DFA of ``formula_text``, or with
    ``rules`` (``"a->b:5"``, ``"a->~:12"``, ``"~->b:3"``) the relaxed product.

    Raises
    ------
    FormulaSyntaxError, NotCoSafeError, RelaxationError, AutomatonError, TlplanError
        For a bad formula, rule, format or backend.
    LimitError
        An automaton with more than ``max_states`` states.
    """
    from tlplan.logic.translate import translate
    from tlplan.relax.product import relaxed_product
    from tlplan.relax.wfse import WFSE, parse_rule
    from tlplan.report.automaton import check_format, render

    check_format(fmt)  # before the translation, which may take long
    dfa = translate(formula_text, backend=backend, max_states=max_states)
    if not rules:
        return render(dfa, fmt)
    wfse = WFSE.from_rules([parse_rule(r) for r in rules])
    return render(relaxed_product(dfa, wfse, max_states), fmt)


def read_solution(solution_file: Path) -> dict:
    """A ``tlplan solve`` JSON document from a file; :class:`SolutionError` if unreadable."""
    import json

    from tlplan.errors import SolutionError
    from tlplan.inputs import MAX_SOLUTION_BYTES, read_bytes

    data = read_bytes(solution_file, "solution file", MAX_SOLUTION_BYTES, SolutionError)
    try:
        doc = json.loads(data.decode("utf-8-sig"), parse_constant=_no_constant)
    except (UnicodeDecodeError, json.JSONDecodeError, ValueError) as err:
        raise SolutionError(f"{solution_file}: cannot read the solution: {err}") from None
    except RecursionError:
        raise SolutionError(f"{solution_file}: cannot read the solution: nested too deeply") from None
    if not isinstance(doc, dict):
        raise SolutionError(f"{solution_file}: expected a JSON object as written by `tlplan solve`")
    return doc


def _no_constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def plot_command(
    problem_file: Path, solution_file: Path, output: Path, cache_dir, extent: str = "route", dpi: float | None = None
) -> int:
    """``tlplan plot``: draw a plan on its grid or road map (PNG, PDF or SVG, by the extension; ``-``: PNG on stdout)."""
    from tlplan.planner import build
    from tlplan.report.output import check_outputs
    from tlplan.report.plot import DPI, figure_format, plot_solution

    check_outputs({"-o": output})
    figure_format(output)  # a wrong extension fails before any work
    doc = read_solution(solution_file)
    planning = build(load(problem_file, None, quiet=True), cache_dir)
    plot_solution(planning, doc, output, extent=extent, dpi=dpi or DPI)
    return EXIT_OK


def report_rows(
    rows: list[dict], title: str, csv_file: str | Path | None, plot_file: str | Path | None, quiet: bool
) -> None:
    """Rows of a sweep or study out: a table on a terminal, else JSON on stdout
    (and the table on stderr when that is a terminal); CSV to ``csv_file``
    (``-``: stdout, instead of the JSON, as when ``plot_file`` is ``-``)."""
    import json

    from rich.console import Console

    from tlplan.report.output import emit, is_stdout
    from tlplan.report.sweep import rows_csv, rows_table

    if csv_file is not None:
        emit(rows_csv(rows), csv_file)
    if is_stdout(csv_file) or is_stdout(plot_file):
        return  # stdout carries the CSV or the PNG instead of the JSON rows
    if sys.stdout is not None and sys.stdout.isatty():
        Console().print(rows_table(rows, title))
        return
    emit(json.dumps(rows, indent=1) + "\n", None)
    if not quiet and sys.stderr.isatty():
        Console(stderr=True).print(rows_table(rows, title))


def _check_figure(plot_file: Path | None) -> None:
    """A ``--plot`` file with an extension figures cannot have fails before the searches run."""
    if plot_file is not None:
        from tlplan.report.plot import figure_format

        figure_format(plot_file)


def progress_bar(total: int, quiet: bool):
    """A rich progress bar on stderr when it is a terminal, else a do-nothing context;
    either way ``with ... as step: step(msg)`` advances it."""
    import contextlib

    if quiet or not sys.stderr.isatty():
        return contextlib.nullcontext(lambda _msg: None)
    from rich.console import Console
    from rich.progress import Progress

    @contextlib.contextmanager
    def bar():
        with Progress(console=Console(stderr=True), transient=True) as progress:
            task = progress.add_task("searching", total=total)
            yield lambda msg: progress.update(task, advance=1, description=msg)

    return bar()


def sweep_gamma_command(
    problem_file: Path,
    gammas: str,
    *,
    engine: str,
    lam,
    cache_dir,
    csv_file: Path | None,
    plot_file: Path | None,
    quiet: bool,
    workers: int | None = None,
) -> int:
    """``tlplan sweep-gamma``: h0, then the paper heuristic at each gamma, as cells of one
    problem (built once per process), in this process or on ``workers`` Dask workers."""
    from tlplan.batch.sweeps import sweep_cells, sweep_rows
    from tlplan.report.output import check_outputs
    from tlplan.studies import exit_status as sweep_status
    from tlplan.studies import parse_gammas

    check_outputs({"--csv": csv_file, "--plot": plot_file})
    values = parse_gammas(gammas)
    _check_figure(plot_file)
    rows_of = cell_runner(workers, cache_dir)
    show_notices(quiet)
    problem = load(problem_file, lam, quiet)
    cells = sweep_cells(problem, values, engine)
    with progress_bar(len(cells), quiet) as step:
        rows = sweep_rows(cells, rows_of, progress=step)
    report_rows(rows, f"tlplan sweep-gamma: {problem.name}", csv_file, plot_file, quiet)
    if plot_file is not None and len(rows) > 1:
        from tlplan.report.plot import plot_sweep

        plot_sweep(rows, plot_file, f"{problem.name}: γ sweep ({engine})")
    return sweep_status(rows)


def cell_runner(workers: int | None, cache_dir):
    """How ``sweep-gamma`` and ``study`` run their cells: in this process (no ``--workers``,
    or 0), else on a local Dask cluster of that many workers -- as ``tlplan batch`` does."""
    import functools

    from tlplan.batch.runner import cluster_rows, inline_rows, require_distributed

    cache = str(cache_dir) if cache_dir is not None else None
    if not workers:
        return functools.partial(inline_rows, cache_dir=cache)
    require_distributed()
    return functools.partial(cluster_rows, workers=workers, cache_dir=cache)


def study_command(
    kind: str,
    problem_file: Path,
    values: str,
    *,
    gamma: float,
    engine: str,
    lam,
    cache_dir,
    csv_file: Path | None,
    plot_file: Path | None,
    quiet: bool,
    workers: int | None = None,
) -> int:
    """``tlplan study random-labels|env-size``: h0 against the paper heuristic over
    ``random_labels`` seeds or ``N x N`` grid sizes (the paper's Fig. 6)."""
    from tlplan.batch.sweeps import study_cells, sweep_rows
    from tlplan.report.output import check_outputs
    from tlplan.studies import exit_status as study_status
    from tlplan.studies import parse_values

    check_outputs({"--csv": csv_file, "--plot": plot_file})
    key, option, xlabel = {
        "random-labels": ("seed", "--seeds", "random_labels seed"),
        "env-size": ("side", "--sizes", "environment size |X| (states)"),
    }[kind]
    variants = parse_values(values, option, integer=True)
    _check_figure(plot_file)
    rows_of = cell_runner(workers, cache_dir)
    show_notices(quiet)
    problem = load(problem_file, lam, quiet)
    cells = study_cells(problem, key, variants, gamma, engine)
    with progress_bar(len(cells), quiet) as step:
        rows = sweep_rows(cells, rows_of, progress=step, variant=key)
    title = f"tlplan study {kind}: {problem.name}, γ={gamma:g}"
    report_rows(rows, title, csv_file, plot_file, quiet)
    if plot_file is not None:
        from tlplan.report.plot import plot_study

        plot_study(rows, plot_file, title, xlabel, logx=kind == "env-size")
    return study_status(rows)


def batch_command(
    campaign_file: Path,
    *,
    output: Path | None,
    as_json: bool,
    workers: int | None,
    scheduler: str | None,
    retry_failed: bool,
    time_limit: float | None,
    cache_dir: Path | None,
    quiet: bool,
) -> int:
    """``tlplan batch``: a campaign's cells on Dask, rows streamed to ``output``; 0 when
    no cell failed, 1 when some did (their rows say why)."""
    import dataclasses
    import functools
    import json

    from tlplan.batch import load_campaign, run_campaign
    from tlplan.batch.runner import cluster_rows, inline_rows, require_distributed
    from tlplan.errors import TlplanError
    from tlplan.report.output import emit
    from tlplan.report.rows import results_format

    if output is None and not as_json:
        raise TlplanError("nothing to write: give -o results.csv (or .parquet) and/or --json")
    if output is not None:
        results_format(output)
    if workers != 0:
        require_distributed()
    campaign = load_campaign(campaign_file)
    if time_limit is not None:
        campaign.cells = [dataclasses.replace(cell, time_limit=time_limit) for cell in campaign.cells]
    if not quiet:
        for warning in campaign.warnings:
            print(f"warning: {warning}", file=sys.stderr)
    cache = str(cache_dir) if cache_dir is not None else None
    if workers == 0:  # in this process, one cell after another: no cluster to start
        rows_of = functools.partial(inline_rows, cache_dir=cache)
    else:
        rows_of = functools.partial(cluster_rows, workers=workers, scheduler=scheduler, cache_dir=cache)
    with batch_progress(quiet) as (on_start, on_row):
        try:
            run = run_campaign(campaign, rows_of, output, retry_failed, on_row=on_row, on_start=on_start)
        except KeyboardInterrupt:
            if output is not None:
                print(f"interrupted: every finished cell is in {output}; rerun to go on", file=sys.stderr)
            raise
    if as_json:
        emit(json.dumps(run.rows, indent=1) + "\n", None)
    if not quiet:
        where = f" -> {output}" if output is not None else ""
        print(
            f"{campaign.name}: {len(campaign.cells)} cells, {run.ran} run, {run.skipped} already recorded, "
            f"{run.failed} failed{where}",
            file=sys.stderr,
        )
    return 1 if run.failed else EXIT_OK


def batch_progress(quiet: bool):
    """A rich bar of cells done and failed, with an ETA, on a terminal's stderr; the
    context gives the ``(on_start, on_row)`` callbacks of :func:`tlplan.batch.run_campaign`."""
    import contextlib

    if quiet or not sys.stderr.isatty():
        return contextlib.nullcontext((lambda _n: None, lambda _row: None))
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    @contextlib.contextmanager
    def bar():
        columns = (
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("[red]{task.fields[failed]} failed"),
            TimeRemainingColumn(),
        )
        with Progress(*columns, console=Console(stderr=True), transient=True) as progress:
            task = progress.add_task("cells", total=None, failed=0)
            failed = 0

            def on_start(total: int) -> None:
                progress.update(task, total=total)

            def on_row(row: dict) -> None:
                nonlocal failed
                failed += row["status"] == "error"
                progress.update(task, advance=1, failed=failed, description=row["problem"])

            yield on_start, on_row

    return bar()


def warmup_command(check: bool, quiet: bool) -> int:
    """``tlplan warmup``: compile everything into numba's cache (or, with ``check``, only
    say whether it is there: exit 0 if so, 1 if not); a JSON report on stdout."""
    import json

    from tlplan import jitcache
    from tlplan.report.output import emit

    show_notices(quiet)
    parts = {part: {"cached": jitcache.is_cached(part)} for part in jitcache.PARTS}
    if not check:
        for part, done in jitcache.warmup().items():
            parts[part].update(done)
    doc = {"cache_dir": str(jitcache.cache_dir()), "parts": parts}
    emit(json.dumps(doc, indent=2) + "\n", None)
    if not quiet and sys.stderr.isatty():
        from rich.console import Console

        console = Console(stderr=True)
        for part, facts in parts.items():
            what = jitcache.PARTS[part][2]
            if check:
                console.print(f"{what}: {'cached' if facts['cached'] else 'not cached'}")
            else:
                verb = "compiled" if facts["compiled"] else "loaded from the cache"
                console.print(f"{what}: {verb} in {facts['seconds']:.1f} s")
        console.print(f"cache: {doc['cache_dir']}")
    if check and not all(facts["cached"] for facts in parts.values()):
        return 1
    return EXIT_OK
