"""``alrun FILE.al``: options in, API calls, exit codes out.  No physics here.

Exit codes (``errors.exit_code``): 0 success, 1 the script's fault (syntax, meaning,
run time), 2 usage (bad options, a missing file), 3 a bug in alrun.  Errors are one
message on stderr, never a traceback; ``--debug`` shows it for bug reports.
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import click

from . import __version__


def _parse_set(ctx, param, values):
    """``NAME=VALUE`` pairs -> {name: float}, refusing anything else."""
    pairs = {}
    for item in values:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise click.BadParameter(f"{item!r} is not NAME=VALUE", ctx, param)
        try:
            pairs[name.strip()] = float(value)
        except ValueError:
            raise click.BadParameter(f"{item!r}: {value.strip()!r} is not a number", ctx, param)
    return pairs


def _parse_point(ctx, param, value):
    """``--linearize NAME=VALUE,...`` -> {name: float} (empty: the INPUT values)."""
    if value is None:
        return None
    items = [item for item in value.split(",") if item.strip()]
    return _parse_set(ctx, param, items)


def _parse_names(ctx, param, value):
    return [name.strip() for name in (value or "").split(",") if name.strip()]


def _parse_sweep(ctx, param, values):
    """``NAME=v1,v2,...`` items -> {name: [value texts]}, each value a number."""
    sweeps = {}
    for item in values:
        name, sep, listed = item.partition("=")
        texts = [v.strip() for v in listed.split(",")]
        if not sep or not name.strip() or not all(texts):
            raise click.BadParameter(f"{item!r} is not NAME=VALUE,VALUE,...", ctx, param)
        for text in texts:
            try:
                float(text)
            except ValueError:
                raise click.BadParameter(f"{item!r}: {text!r} is not a number", ctx, param)
        if name.strip().lower() in {n.lower() for n in sweeps}:
            raise click.BadParameter(f"{name.strip()} is swept twice", ctx, param)
        sweeps[name.strip()] = texts
    return sweeps


def _files_note(files: list) -> str:
    shown = ", ".join(str(f) for f in files[:3])
    more = f" and {len(files) - 3} more" if len(files) > 3 else ""
    return f"{len(files)} file{'s' * (len(files) != 1)} ({shown}{more})"


def _echo_table(result, path, table_format: str) -> None:
    """The table on stdout: Autolev's rows and note, or the CSV/JSON file's text."""
    if table_format != "autolev":
        click.echo(path.read_text(encoding="utf-8"), nl=False)
        return
    from .outputs.table import format_row, heading

    click.echo(heading(result.names, result.units), nl=False)
    click.echo("".join(format_row(r) for r in result.rows), nl=False)
    click.echo(f"\n Output is in the file {path}")


def _single(model, numeric, overrides, outputs, script, quiet, show_progress, strict):
    """One run: warn about missing inputs, simulate (with a bar if long), write, echo."""
    from . import api
    from .backends.simulate import resolve_inputs, violated_constraints
    from .progress import LazyBar

    inputs = resolve_inputs(model, api.check_overrides(model, overrides))
    _warn_missing(inputs.missing, strict)
    for constraint, residual in violated_constraints(model, inputs):
        click.echo(f"warning: the configuration constraint {constraint} = 0 is {residual:g} "
                   "at the start; the run keeps that error", err=True)
    with LazyBar(100, "simulating", enabled=show_progress) as bar:
        result = api.run_inputs(model, inputs, numeric, progress=bar.fraction)
    files = api.save(model, result, outputs, script=script.name, changes=overrides)
    note = api.code_note(model, files[0])
    if note and not quiet:
        click.echo(note, err=True)
    if not quiet:
        _echo_table(result, files[0], outputs.format)
    return files, len(result.rows)


def _sweep(model, overrides, sweeps, jobs, outputs, script, quiet, show_progress, strict):
    """Every combination of the swept values: one summary line per trial on stdout."""
    from . import api, sweep
    from .backends.simulate import resolve_inputs
    from .progress import LazyBar

    planned = sweep.trials(model, sweeps, overrides)
    inputs = resolve_inputs(model, api.check_overrides(model, planned[0].overrides))
    _warn_missing(inputs.missing, strict)
    with LazyBar(len(planned), "trials", enabled=show_progress) as bar:
        done = sweep.run_trials(model, planned, outputs, script.name, jobs, bar.update)
    if not quiet:
        for finished in done:
            click.echo(sweep.summary(model, finished))
    return [f for d in done for f in d.files], sum(d.rows for d in done)


def _transcript(model, script, outdir, show: bool) -> None:
    """Write ``<script>.all`` (every run does) and, with ``--transcript``, print it."""
    from . import api

    outdir.mkdir(parents=True, exist_ok=True)
    path = api.write_transcript(model, script, outdir)
    if show:
        click.echo(path.read_text(encoding="utf-8"), nl=False)


def _emit(model, overrides, sweeps, kind, outdir) -> None:
    """--emit: write the program, whose defaults are the overrides; no simulation."""
    from . import api
    from .backends.simulate import resolve_inputs
    from .errors import UsageError

    if sweeps:
        raise UsageError("--emit writes one program; run it once per trial instead of --sweep")
    _warn_missing(resolve_inputs(model, api.check_overrides(model, overrides)).missing)
    click.echo(f"wrote {api.write_program(model, kind, overrides, outdir)}")


def _warn_missing(names, strict: bool = False) -> None:
    """Name each input that defaults to 0.0; with ``--strict`` refuse to run instead."""
    if strict and names:
        from .errors import AlrunError

        raise AlrunError(f"no INPUT value for {', '.join(names)} (give it with INPUT "
                         f"{names[0]} = ... or --set {names[0]}=...; without --strict "
                         "it would be 0.0)")
    for name in names:
        click.echo(f"warning: {name} has no INPUT value and is 0.0 "
                   f"(give it with INPUT {name} = ... or --set {name}=...)", err=True)


@click.command(context_settings={"help_option_names": ["-h", "--help"]})
@click.argument("script", type=click.Path(dir_okay=True, path_type=Path))
@click.option("--tfinal", type=float, help="Final time (the same as --set TFINAL=T).")
@click.option("--set", "overrides", multiple=True, callback=_parse_set, metavar="NAME=VALUE",
              help="Override an INPUT value, in the script's units (repeatable).")
@click.option("--sweep", "sweeps", multiple=True, callback=_parse_sweep,
              metavar="NAME=V1,V2,...",
              help="Run one trial per value (repeatable: every combination); each trial's "
                   "files are named after its values, as project2_TB-10_TC-20.1.")
@click.option("--jobs", "-j", type=click.IntRange(min=1),
              help="Processes for --sweep trials  [default: the number of cores]")
# The names of formats.FORMATS, spelled out so that --help need not import NumPy (a test
# keeps the two equal).
@click.option("--format", "table_format", default="autolev", show_default=True,
              type=click.Choice(["autolev", "csv", "json"], case_sensitive=False),
              help="Table format: Autolev's .1, CSV with a header row, or JSON.")
@click.option("--plot", is_flag=True,
              help="Also write PNG plots: coordinates, speeds, outputs, NAME_x/NAME_y paths "
                   "(needs matplotlib: pip install 'alrun[plot]').")
@click.option("--outdir", type=click.Path(file_okay=False, path_type=Path), default=Path("."),
              show_default=True, help="Folder for the output files.")
@click.option("--quiet", "-q", is_flag=True,
              help="Print nothing but warnings and errors (no table, no progress, no summary).")
@click.option("--transcript", "show_transcript", is_flag=True,
              help="Also print the Autolev transcript (FILE.all) on stdout.")
@click.option("--emit", metavar="LANG", help="Write a standalone program (py) instead of "
              "simulating; --set/--tfinal become its defaults.")
@click.option("--linearize", "point", callback=_parse_point, metavar="NAME=VALUE,...",
              help="Write the linear model about this point (other values: the INPUTs): "
                   "A, B, C, D and A's eigenvalues, to <name>_linear.txt (.json with "
                   "--format json), instead of simulating.")
@click.option("--inputs", "linear_inputs", callback=_parse_names, metavar="NAME,...",
              help="With --linearize: the constants or SPECIFIED quantities of B and D.")
@click.option("--strict", is_flag=True,
              help="Refuse to run when a constant or initial value has no INPUT value.")
@click.option("--debug", is_flag=True, help="Show Python tracebacks (for bug reports).")
@click.option("--no-cache", is_flag=True,
              help="Derive the model afresh and do not store it (see ALRUN_CACHE_DIR).")
@click.version_option(__version__, prog_name="alrun")
def main(script, tfinal, overrides, sweeps, jobs, table_format, plot, outdir, quiet, show_transcript,
         emit, point, linear_inputs, strict, debug, no_cache):
    """Run the Autolev script SCRIPT and write its output table.

    \b
    Examples:
      alrun examples/project2.al --tfinal 0.5
      alrun examples/project2.al --set TB=-10 --set TC=-20 --outdir trials
      alrun examples/project2.al --tfinal 0.5 --sweep TB=-10,-20 --sweep TC=-10,-20 --plot
      alrun examples/project2.al --format csv --quiet
      alrun examples/project2.al --emit py
      alrun Whipple.al --linearize u6=-16.6667 --inputs Tphi,Tdelta

    \b
    Shell completion (bash; zsh and fish likewise):
      eval "$(_ALRUN_COMPLETE=bash_source alrun)"
    """
    from .errors import exit_code, format_error

    if not debug:
        warnings.simplefilter("ignore")  # NumPy's overflow chatter is not a message
    text = None
    try:
        from . import api, cache

        started = time.perf_counter()
        text = api.read_script(script)
        if api.is_blank(text):
            click.echo(f"{script}: the script is empty; there is nothing to run", err=True)
            return
        model, numeric = cache.load(text, str(script), use_cache=not no_cache)
        for note in model.notes:
            click.echo(f"warning: {note}", err=True)
        if not model.has_dynamics and model.algebraic is None and emit is None:
            _transcript(model, script, outdir, show_transcript)
            click.echo(f"{script}: evaluated; it has no KANE() equations to simulate", err=True)
            return
        if tfinal is not None:
            overrides = {**overrides, "TFINAL": tfinal}
        if emit is not None:
            _emit(model, overrides, sweeps, emit, outdir)
            return
        if point is not None:
            _linearize(model, {**overrides, **point}, linear_inputs, outdir,
                       table_format.lower(), quiet)
            return
        if plot:
            from .outputs.plot import require_matplotlib

            require_matplotlib()
        api.check_overrides(model, overrides)  # usage errors before any file is written
        _transcript(model, script, outdir, show_transcript)
        derived = time.perf_counter()
        outputs = api.Outputs(outdir, table_format.lower(), plot)
        show_progress = not quiet and sys.stdout.isatty()
        if sweeps:
            files, rows = _sweep(model, overrides, sweeps, jobs, outputs, script, quiet,
                                 show_progress, strict)
        else:
            files, rows = _single(model, numeric, overrides, outputs, script, quiet,
                                  show_progress, strict)
        if not quiet:
            click.echo(f"alrun: {rows} rows, {_files_note(files)}; derived in "
                       f"{derived - started:.1f} s, ran in {time.perf_counter() - derived:.1f} s",
                       err=True)
    except Exception as error:  # every failure is one message, never a traceback
        if debug:
            raise
        error = _as_alrun_error(error)
        click.echo(format_error(error, text, script), err=True)
        sys.exit(exit_code(error))


def _linearize(model, point, inputs, outdir, table_format, quiet) -> None:
    from . import api

    suffix = ".json" if table_format == "json" else ".txt"
    outdir.mkdir(parents=True, exist_ok=True)
    path = outdir / f"{model.name}_linear{suffix}"
    text = api.write_linear(api.linearize(model, point, inputs), path, table_format)
    if not quiet:
        click.echo(text, nl=False)
        click.echo(f"alrun: the linear model is in {path}", err=True)


def _as_alrun_error(error: Exception):
    """Any failure as an ``AlrunError``, so that the user sees one line, never a traceback."""
    from .errors import AlrunError, InternalError, UsageError

    if isinstance(error, AlrunError):
        return error
    if isinstance(error, RecursionError):
        return AlrunError("the script nests expressions too deeply")
    if isinstance(error, OSError):  # making the output folder, writing a plot
        return UsageError(f"cannot write it ({error.strerror or error})",
                          file=error.filename and str(error.filename))
    return InternalError(f"alrun failed ({type(error).__name__}: {error}); "
                         "please report it, with --debug output")
