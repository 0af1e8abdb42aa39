"""The ``tlplan`` command line: thin click commands over the library.

JSON goes to stdout, human summaries to stderr.  Exit status
(:mod:`tlplan.settings`): 0 solved (or verified), 1 a plan that fails
``verify`` (``batch``: some cell failed), 2 bad input, 3 infeasible, 4 a limit
was reached, 5 an output could not be written, 130 interrupted (SIGINT), 143
terminated (SIGTERM).  See docs/reliability.md.
"""

from __future__ import annotations

import functools
import math
import sys
import warnings
from pathlib import Path

import click

from tlplan import guard
from tlplan.errors import LimitError, TlplanError
from tlplan.settings import (
    CITY_NODES,
    DEFAULT_ENGINE,
    DEFAULT_GAMMA,
    DEFAULT_LAMBDA,
    ENGINES,
    EXIT_INPUT,
    EXIT_INTERRUPT,
    EXIT_LIMIT,
    HEURISTICS,
    USA_NODES,
)


def user_errors(command):
    """Turn user mistakes and faults of the machine into a one-line message and
    an exit status (see the module docstring) — never a traceback."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        guard.install_signal_handlers()
        warnings.showwarning = _one_line_warning
        try:
            return command(*args, **kwargs)
        except Exception as err:  # noqa: BLE001 - classified below, re-raised if it is a bug
            _exit_for(err)
            raise
        except KeyboardInterrupt as err:
            _exit_for(err)

    return wrapper


def _exit_for(err: BaseException) -> None:
    """Print the message of ``err`` and exit, if it is a user's mistake, a limit,
    a signal or a fault of the machine (also when compiled code wrapped it)."""
    cause = _cause(err)
    if isinstance(cause, KeyboardInterrupt):
        click.echo("interrupted", err=True)
        sys.exit(getattr(cause, "exit_code", EXIT_INTERRUPT))
    if isinstance(cause, LimitError):
        click.echo(str(cause), err=True)
        sys.exit(cause.exit_code)
    if isinstance(cause, TlplanError):
        click.echo(f"error: {cause}", err=True)
        sys.exit(cause.exit_code)
    if isinstance(cause, MemoryError):
        click.echo("error: out of memory (try a smaller problem or --memory-limit)", err=True)
        sys.exit(EXIT_LIMIT)
    if isinstance(cause, RecursionError):
        click.echo("error: the input is nested too deeply", err=True)
        sys.exit(EXIT_INPUT)


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    click.echo(f"warning: {message}", err=True)


def _cause(err: BaseException) -> BaseException:
    """``err``, or the signal or limit inside it: an exception raised while numba's
    dispatcher returns surfaces as a ``SystemError`` whose context is the real one."""
    seen: BaseException | None = err
    while seen is not None:
        if isinstance(seen, (KeyboardInterrupt, LimitError)):
            return seen
        seen = seen.__cause__ or seen.__context__
    return err


class Finite(click.ParamType):
    """A finite float within ``[min, max]`` (``nan`` and ``inf`` refused)."""

    name = "float"

    def __init__(self, min: float | None = None, max: float | None = None):
        self.min, self.max = min, max

    def convert(self, value, param, ctx):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            number = float(value)
        else:
            try:
                number = float(value)
            except (TypeError, ValueError):
                self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        if (self.min is not None and number < self.min) or (self.max is not None and number > self.max):
            bounds = f">= {self.min:g}" if self.max is None else f"in [{self.min:g}, {self.max:g}]"
            self.fail(f"{value!r} is not {bounds}", param, ctx)
        return number


#: An output option's value: a file name, or ``-`` for stdout (checked by report/output.py).
OUTPUT = click.Path(path_type=str, allow_dash=True)


def cache_option(command):
    return click.option(
        "--cache-dir",
        type=click.Path(file_okay=False, path_type=Path),
        default=None,
        help="Where converted graphs are cached (default $XDG_CACHE_HOME/tlplan or ~/.cache/tlplan).",
    )(command)


def max_states_option(command):
    return click.option(
        "--max-states",
        type=click.IntRange(min=1),
        default=guard.DEFAULT_MAX_STATES,
        show_default=True,
        help="Stop (exit 4) when the DFA or the relaxed automaton would have more states.",
    )(command)


def search_options(command):
    """Options shared by every command that runs a search."""
    options = [
        click.option(
            "--heuristic",
            type=click.Choice(HEURISTICS),
            default=None,
            help="admissible (optimal, default), zero (Dijkstra, optimal) or paper (gamma*d_min, fast, not optimal).",
        ),
        click.option(
            "--engine",
            type=click.Choice(ENGINES),
            default=DEFAULT_ENGINE,
            show_default=True,
            help="auto (Python, handing large searches to the compiled kernel), kernel (compiled), python "
            "(the kernel's search, not compiled), reference (the paper's Alg. 1) or explicit (networkx product).",
        ),
        click.option(
            "--gamma",
            type=Finite(min=0),
            default=None,
            help=f"Scale of the paper heuristic (default: the problem's gamma:, else {DEFAULT_GAMMA:g}).",
        ),
        click.option(
            "--lambda",
            "lam",
            type=Finite(min=0),
            default=None,
            help="Weight of the relaxation penalty in J = travel + lambda*penalty "
            f"(default: the problem's lambda:, else {DEFAULT_LAMBDA:g}).",
        ),
        click.option(
            "--time-limit",
            type=Finite(min=0),
            default=None,
            help="Stop after S seconds of the whole run (loading, automata, precomputation, search).",
        ),
        click.option("--max-expanded", type=click.IntRange(min=0), default=None, help="Stop after N expansions."),
        click.option(
            "--memory-limit",
            type=Finite(min=1),
            default=None,
            help="Stop when the run has taken MB of memory (the growth of the process, or the search's arrays).",
        ),
        max_states_option,
        cache_option,
    ]
    for option in reversed(options):
        command = option(command)
    return command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="tlplan")
def main():
    """Temporal-logic path planning with user preferences on relaxed task satisfaction."""
    warnings.showwarning = _show_warning


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """The library's warnings about a problem (a label on no node, a far snap) as ``warning: ...``."""
    from tlplan.env.labels import LabelWarning

    if issubclass(category, LabelWarning):
        click.echo(f"warning: {message}", err=True)
    else:
        click.echo(warnings.formatwarning(message, category, filename, lineno, line), err=True, nl=False)


@main.command()
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@search_options
@click.option(
    "-o",
    "--output",
    type=OUTPUT,
    default=None,
    help="Write the JSON here (atomically) instead of stdout.",
)
@click.option(
    "--geojson",
    type=OUTPUT,
    default=None,
    help="Also write the trajectory and labelled nodes as GeoJSON (OSM/GraphML problems); - for stdout.",
)
@click.option("-q", "--quiet", is_flag=True, help="No summary or warnings on stderr.")
@user_errors
def solve(
    problem_file,
    heuristic,
    engine,
    gamma,
    lam,
    time_limit,
    max_expanded,
    memory_limit,
    max_states,
    cache_dir,
    output,
    geojson,
    quiet,
):
    """Solve PROBLEM_FILE (- for stdin) and print the plan as JSON."""
    from tlplan.commands import solve_command

    code = solve_command(
        problem_file,
        heuristic=heuristic,
        engine=engine,
        gamma=gamma,
        lam=lam,
        time_limit=time_limit,
        max_expanded=max_expanded,
        memory_limit=memory_limit,
        max_states=max_states,
        cache_dir=cache_dir,
        output=output,
        geojson=geojson,
        quiet=quiet,
    )
    sys.exit(code)


@main.command()
@click.argument("formula")
@click.option(
    "--relax",
    "rules",
    multiple=True,
    metavar="RULE",
    help="A relaxation rule: a->b:5 (substitution), a->~:12 (deletion), ~->b:3 (insertion).",
)
@click.option("--format", "fmt", type=click.Choice(["text", "json", "dot", "hoa"]), default="text", show_default=True)
@click.option(
    "--backend",
    type=click.Choice(["native", "spot"]),
    default="native",
    show_default=True,
    help="Translate with tlplan's own translator or with Spot (when `import spot` works).",
)
@max_states_option
@user_errors
def automaton(formula, rules, fmt, backend, max_states):
    """Print the DFA of FORMULA, or the relaxed specification automaton when rules are given."""
    from tlplan.commands import automaton_command
    from tlplan.report.output import write_stdout

    write_stdout(automaton_command(formula, list(rules), fmt, backend, max_states))


@main.command()
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("solution_file", type=click.Path(dir_okay=False, path_type=Path))
@cache_option
@click.option(
    "--use-cache",
    is_flag=True,
    help="Read the environment from the graph cache that solve uses (default: rebuild it from its source files).",
)
@click.option("-q", "--quiet", is_flag=True, help="Print nothing when the plan is valid.")
@user_errors
def verify(problem_file, solution_file, cache_dir, use_cache, quiet):
    """Re-check the plan in SOLUTION_FILE against PROBLEM_FILE, independently of the search.

    Exit 0 when the trajectory follows the environment from the start, every
    relaxation is an allowed rule at its stated cost, the DFA accepts the spec
    word and the costs add up; exit 1 with the first lie otherwise, exit 2 for a
    malformed plan (with the key path).  Either file may be - (stdin).
    """
    from tlplan.commands import verify_command

    sys.exit(verify_command(problem_file, solution_file, cache_dir, quiet, use_cache=use_cache))


@main.command()
@click.option(
    "--check",
    is_flag=True,
    help="Compile nothing; exit 0 if the cache holds everything, 1 if a run would compile.",
)
@click.option("-q", "--quiet", is_flag=True, help="Nothing on stderr.")
@user_errors
def warmup(check, quiet):
    """Compile the search kernel, the heuristic's Dijkstra and the DIMACS reader into the cache, once.

    Later runs, in any process, load them instead of compiling (10-20 s).  The
    cache is $XDG_CACHE_HOME/tlplan/numba (or $NUMBA_CACHE_DIR): bake it into a
    CI image with `tlplan warmup`, or keep that folder between CI runs.  Prints
    a JSON report on stdout.
    """
    from tlplan.commands import warmup_command

    sys.exit(warmup_command(check, quiet))


@main.command()
@click.option(
    "--output",
    type=OUTPUT,
    default=None,
    help="Write the Markdown report here (make bench: docs/benchmarks.md); else stdout.",
)
@click.option(
    "--workdir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Where the synthetic graph, problems and caches go (default: the tlplan cache dir).",
)
@click.option("--seed", type=int, default=1, show_default=True, help="Seed of the synthetic graph and labels.")
@click.option(
    "--workload",
    "names",
    multiple=True,
    type=click.Choice(["phi1", "phi1-relax", "phi2", "phi2-relax", "phi3", "phi3-relax"]),
    help="Run only these workloads (repeatable; default all six).",
)
@click.option("--city/--no-city", default=True, show_default=True, help="Also run the tasks on Liechtenstein.")
@click.option(
    "--osm-file",
    type=click.Path(dir_okay=False, path_type=Path),
    default=Path("../shared/data/osm/liechtenstein.osm.pbf"),
    show_default=True,
    help="The Liechtenstein extract of the city runs (left out when it is missing).",
)
@click.option(
    "--sweep/--no-sweep",
    default=True,
    show_default=True,
    help="Choose the paper heuristic's gammas by a sweep, as the paper did (else its own gammas).",
)
@click.option(
    "--time-limit",
    type=Finite(min=1),
    default=300,
    show_default=True,
    help="Search time limit of each run, seconds.",
)
@click.option(
    "--nodes",
    type=click.IntRange(min=100),
    default=CITY_NODES,
    show_default=True,
    help="Size of the synthetic graph (arcs scale with it); smaller for a quick look.",
)
@click.option(
    "--batch",
    "batch_only",
    is_flag=True,
    help="Instead: campaigns of the workloads, tlplan batch on 1 and 2 workers against tlplan solve processes"
    " (make bench-batch: docs/batch-benchmarks.md).",
)
@click.option(
    "--startup",
    "startup_only",
    is_flag=True,
    help="Instead: first runs, with an empty JIT cache and a warm one (supermarket and the six workloads);"
    " replaces its section of --output (make bench-startup: docs/benchmarks.md).",
)
@click.option(
    "--scale",
    "scale_only",
    is_flag=True,
    help="Instead: phi1 on a generated map the size of the DIMACS USA road network (1.4 GB of text, some"
    " 10 GB of memory to generate), country-wide and local (make bench-scale: docs/benchmarks-scale.md).",
)
@click.option(
    "--scale-nodes",
    type=click.IntRange(min=10_000),
    default=USA_NODES,
    show_default=True,
    help="With --scale: nodes of the generated map (arcs in the USA graph's ratio).",
)
@click.option(
    "--runs",
    type=click.IntRange(min=1),
    default=3,
    show_default=True,
    help="With --startup or --scale: processes per measurement.",
)
@user_errors
def bench(
    output,
    workdir,
    seed,
    names,
    city,
    osm_file,
    sweep,
    time_limit,
    nodes,
    batch_only,
    startup_only,
    scale_only,
    scale_nodes,
    runs,
):
    """Measure the paper's Table I workloads with every engine and heuristic."""
    from rich.console import Console

    from tlplan.bench import run_bench
    from tlplan.report.output import check_outputs, is_stdout, write_stdout

    check_outputs({"--output": output})
    output = None if output is None or is_stdout(output) else Path(output)
    console = Console(stderr=True)
    if scale_only:
        from tlplan.bench_scale import run_scale_bench
        from tlplan.env.cache import default_cache_dir

        text = run_scale_bench(
            output, workdir or default_cache_dir() / "bench-scale", seed, scale_nodes, runs, time_limit, console.log
        )
        if output is None:
            click.echo(text, nl=False)
        return
    if startup_only:
        from tlplan.bench_startup import run_startup_bench
        from tlplan.env.cache import default_cache_dir

        text = run_startup_bench(
            output,
            workdir or default_cache_dir() / "bench",
            seed,
            nodes,
            runs,
            time_limit,
            list(names) or None,
            progress=console.log,
        )
        if output is None:
            click.echo(text, nl=False)
        return
    if batch_only:
        from tlplan.bench_batch import run_batch_bench
        from tlplan.env.cache import default_cache_dir

        text = run_batch_bench(
            output, workdir or default_cache_dir() / "bench", seed, nodes, time_limit, progress=console.log
        )
        if output is None:
            write_stdout(text)
        return
    text = run_bench(
        output,
        workdir,
        seed,
        list(names) or None,
        city,
        sweep,
        time_limit,
        nodes,
        progress=lambda msg: console.log(msg),
        osm_file=osm_file,
    )
    if output is None:
        write_stdout(text)


def report_options(command):
    """Options of the commands that print rows of searches (sweep-gamma, study)."""
    options = [
        click.option(
            "--engine",
            type=click.Choice(ENGINES),
            default=DEFAULT_ENGINE,
            show_default=True,
            help="Search engine of every run.",
        ),
        click.option(
            "--lambda",
            "lam",
            type=Finite(min=0),
            default=None,
            help=f"Weight of the relaxation penalty (default: the problem's lambda:, else {DEFAULT_LAMBDA:g}).",
        ),
        click.option(
            "--csv",
            "csv_file",
            type=OUTPUT,
            default=None,
            help="Also write the rows as CSV here (- for stdout, instead of the JSON rows).",
        ),
        click.option(
            "--plot",
            "plot_file",
            type=OUTPUT,
            default=None,
            help="Also draw cost, runtime and nodes expanded as a PNG here (- for stdout, instead of the JSON rows).",
        ),
        click.option(
            "--workers",
            type=click.IntRange(min=0),
            default=None,
            help="Run the searches on a local Dask cluster of N worker processes, as tlplan batch does"
            " (default: one after another in this process).",
        ),
        cache_option,
        click.option("-q", "--quiet", is_flag=True, help="No progress bar, table or warnings on stderr."),
    ]
    for option in reversed(options):
        command = option(command)
    return command


@main.command("sweep-gamma")
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--gammas",
    required=True,
    metavar="LIST",
    help="Comma-separated gammas and start:stop:step ranges, e.g. 0,1,2,4 or 0:30000:500.",
)
@report_options
@user_errors
def sweep_gamma(problem_file, gammas, engine, lam, csv_file, plot_file, workers, cache_dir, quiet):
    """Solve PROBLEM_FILE with h0, then with the paper heuristic at each gamma (the paper's Fig. 3).

    Prints one row per search (J, relative error to h0, expanded, pushed,
    runtime): a table on a terminal, else JSON.  Exit 3 if infeasible.
    """
    from tlplan.commands import sweep_gamma_command

    sys.exit(
        sweep_gamma_command(
            problem_file,
            gammas,
            engine=engine,
            lam=lam,
            cache_dir=cache_dir,
            csv_file=csv_file,
            plot_file=plot_file,
            quiet=quiet,
            workers=workers,
        )
    )


@main.command()
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("solution_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=OUTPUT,
    required=True,
    help="The figure to write: .png, .pdf or .svg (the format follows the extension; - for a PNG on stdout).",
)
@click.option(
    "--extent",
    type=click.Choice(["route", "map"]),
    default="route",
    show_default=True,
    help="Maps: zoom to the route with a margin, or show the whole map.",
)
@click.option("--dpi", type=click.IntRange(min=20, max=1200), default=None, help="Resolution of PNGs (default 150).")
@cache_option
@user_errors
def plot(problem_file, solution_file, output, extent, dpi, cache_dir):
    """Draw the plan in SOLUTION_FILE on the grid or road map of PROBLEM_FILE."""
    from tlplan.commands import plot_command

    sys.exit(plot_command(problem_file, solution_file, output, cache_dir, extent=extent, dpi=dpi))


@main.group()
def study():
    """h0 against the paper heuristic over variants of a grid problem (the paper's Fig. 6)."""


@study.command("random-labels")
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--seeds",
    required=True,
    metavar="LIST",
    help="random_labels seeds: comma-separated integers and start:stop:step ranges, e.g. 1:20:1.",
)
@click.option("--gamma", type=Finite(min=0), default=4, show_default=True, help="Scale of the paper heuristic.")
@report_options
@user_errors
def study_random_labels(problem_file, seeds, gamma, engine, lam, csv_file, plot_file, workers, cache_dir, quiet):
    """Re-place PROBLEM_FILE's random_labels with each seed; solve with h0 and gamma*d_min (Fig. 6a)."""
    from tlplan.commands import study_command

    sys.exit(
        study_command(
            "random-labels",
            problem_file,
            seeds,
            gamma=gamma,
            engine=engine,
            lam=lam,
            cache_dir=cache_dir,
            csv_file=csv_file,
            plot_file=plot_file,
            quiet=quiet,
            workers=workers,
        )
    )


@study.command("env-size")
@click.argument("problem_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--sizes",
    required=True,
    metavar="LIST",
    help="Grid sides N (an N x N grid each): comma-separated integers and ranges, e.g. 5,10,20:170:30.",
)
@click.option("--gamma", type=Finite(min=0), default=10, show_default=True, help="Scale of the paper heuristic.")
@report_options
@user_errors
def study_env_size(problem_file, sizes, gamma, engine, lam, csv_file, plot_file, workers, cache_dir, quiet):
    """Resize PROBLEM_FILE's grid to each N x N; solve with h0 and gamma*d_min (Fig. 6b)."""
    from tlplan.commands import study_command

    sys.exit(
        study_command(
            "env-size",
            problem_file,
            sizes,
            gamma=gamma,
            engine=engine,
            lam=lam,
            cache_dir=cache_dir,
            csv_file=csv_file,
            plot_file=plot_file,
            quiet=quiet,
            workers=workers,
        )
    )


@main.command()
@click.argument("campaign_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Results file, .csv or .parquet: one row per cell, written as cells finish; a rerun skips recorded cells.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the campaign's rows as JSON on stdout at the end.")
@click.option(
    "--workers",
    type=click.IntRange(min=0),
    default=None,
    help="Worker processes of the local Dask cluster (default: one per core); 0 runs the cells one after"
    " another in this process, without Dask.",
)
@click.option(
    "--scheduler",
    metavar="tcp://HOST:PORT",
    default=None,
    help="Run on a running Dask cluster (see `dask scheduler`, `dask worker`) instead of a local one.",
)
@click.option("--retry-failed", is_flag=True, help="Run again the recorded cells whose status is error or limit.")
@click.option("--time-limit", type=Finite(min=0), default=None, help="Search time limit of every cell, seconds.")
@cache_option
@click.option("-q", "--quiet", is_flag=True, help="No progress bar, summary or warnings on stderr.")
@user_errors
def batch(campaign_file, output, as_json, workers, scheduler, retry_failed, time_limit, cache_dir, quiet):
    """Run the cells of CAMPAIGN_FILE (problems x heuristics x gammas x lambdas x seeds) on Dask.

    Exit 0 when every cell ran (whatever its plan's status), 1 when some cell
    failed (its row has status error and the message), 2 for a bad campaign.
    """
    from tlplan.commands import batch_command

    if workers is not None and scheduler is not None:
        raise click.UsageError("--workers is for the local cluster; a --scheduler has its own workers")
    sys.exit(
        batch_command(
            campaign_file,
            output=output,
            as_json=as_json,
            workers=workers,
            scheduler=scheduler,
            retry_failed=retry_failed,
            time_limit=time_limit,
            cache_dir=cache_dir,
            quiet=quiet,
        )
    )


if __name__ == "__main__":
    main()
