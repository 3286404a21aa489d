"""The ``handarm`` command line. Bad input: one line on stderr, exit status 2, nothing written."""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import click

from handarm_cli._version import __version__
from handarm_cli.defaults import default
from handarm_cli.errors import Interrupted, SpecError, printable
from handarm_cli.formatting import count


def _fail(err: SpecError) -> None:
    click.echo(f"handarm: error: {err.one_line()}", err=True)
    sys.exit(2)


def _say(text: str) -> None:
    """One line on stderr, printable whatever a file name in it holds."""
    click.echo(printable(text), err=True)


def _where(out: Path) -> Path:
    """The folder written, as the output protocol resolved it (no ``..`` or links left)."""
    try:
        return Path(out).resolve()
    except (OSError, RuntimeError):
        return Path(out)


def _resolve_model(ref: str) -> Path:
    from handarm_cli.studies.config_common import resolve_model

    return resolve_model(ref)


def _report_writer(study: str) -> Any:
    """The report writer of a study (imported only when a report is wanted)."""
    import importlib

    # only this study's report module: importing the others costs ~0.3 s of every run
    module, name = {
        "evaluate": ("evaluate", "write_report"),
        "sweep": ("sweep", "write_sweep_report"),
        "fit": ("fit", "write_fit_report"),
        "couple": ("couple", "write_couple_report"),
        "design": ("design", "write_design_report"),
    }[study]
    return getattr(importlib.import_module(f"handarm_cli.reports.{module}"), name)


_limit_option = click.option(
    "--limit",
    "limit_texts",
    multiple=True,
    metavar="NAME=VALUE",
    help="Raise an upper limit for this run (repeat), e.g. frequency_points=50000; "
    "'handarm defaults --limits' lists them (docs/safety.md).",
)


@contextlib.contextmanager
def _study(limit_texts: tuple[str, ...]) -> Iterator[set[Path]]:
    """What a study command runs in: its raised limits, and the record of the files it reads
    (an output folder that holds one is never replaced)."""
    from handarm_cli.defaults import raised_limits
    from handarm_cli.inputs.config_schemas import limit_options
    from handarm_cli.inputs.yamlio import record_inputs

    with raised_limits(limit_options(limit_texts)), record_inputs() as read:
        yield read


def _claim(cfg: Any, read: set[Path]) -> None:
    """Check the output folder before the work (it is checked again when output moves in)."""
    from handarm_cli.studies.output import check_output_target

    check_output_target(cfg.output_dir, {*read, *cfg.inputs()}, cfg.output_origin)


_out_option = click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="Output folder (default: output.dir of the config, else reports/<config or model "
    "names>); an earlier handarm output there is replaced only once the new one is complete.",
)


def _default_option(decl: str, dest: str, name: str, help: str, index: int | None = None):
    """A float option whose default is ``defaults[name]`` (item ``index`` of a pair)."""
    value = default(name) if index is None else default(name)[index]
    return click.option(decl, dest, type=float, default=value, show_default=True, help=help)


def _progress(total: int, unit: str, desc: str) -> Any:
    """A progress bar on stderr, shown on a terminal only."""
    from tqdm import tqdm

    return tqdm(total=total, unit=unit, desc=desc, file=sys.stderr,
                disable=not sys.stderr.isatty(), leave=False)  # fmt: skip


class _Group(click.Group):
    """A group whose usage errors are one line, like every other input error; SIGINT,
    SIGTERM and SIGHUP stop a run cleanly (:func:`handarm_cli.studies.output.command_scope`)."""

    def main(self, *args, **kwargs):
        from handarm_cli.studies.output import command_scope

        kwargs["standalone_mode"] = False
        try:
            with command_scope():
                rv = super().main(*args, **kwargs)
        except Interrupted as sig:
            done = f"; the output was complete: {sig.placed}" if sig.placed else (
                "; nothing was written")  # fmt: skip
            _say(f"handarm: interrupted by {sig.name}{done}")
            sys.exit(128 + sig.signum)
        except MemoryError:
            _say("handarm: error: out of memory; ask for less work (docs/safety.md lists the "
                 "limits) or free memory; nothing was written")  # fmt: skip
            sys.exit(2)
        except click.exceptions.Abort:
            click.echo("handarm: interrupted; nothing was written", err=True)
            sys.exit(130)
        except click.ClickException as exc:
            no_args = getattr(click.exceptions, "NoArgsIsHelpError", ())
            if no_args and isinstance(exc, no_args):
                click.echo(exc.ctx.get_help())
                sys.exit(0)
            hint = ""
            ctx = getattr(exc, "ctx", None)
            if isinstance(exc, click.UsageError) and ctx is not None:
                hint = f" (see '{ctx.command_path} --help')"
            param = getattr(exc, "param", None)
            if isinstance(exc, click.BadParameter) and param is not None:
                name = param.opts[0] if param.opts else param.human_readable_name
                msg = f"command line: {name}: {exc.message}"
            else:
                msg = f"command line: {exc.format_message()}"
            _say(f"handarm: error: {msg}{hint}")
            sys.exit(exc.exit_code)
        sys.exit(rv if isinstance(rv, int) else 0)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="handarm")
def main() -> None:
    """Evaluate biodynamic models of the human hand-arm system.

    Reproduces and extends Rakheja et al. (2002), J. Sound Vib. 249(1): driving-point
    mechanical impedance (DPMI), natural frequencies and damping ratios, and static deflection
    under a feed force, for any model written as a YAML spec (docs/model-spec.md). Sweeps
    grip force, fits chains to a target DPMI, couples hand models to tools and gloves for
    handle vibration and daily exposure (ISO 5349-1), and designs isolated handles.

    \b
    Start with:  handarm evaluate configs/all.yaml
                 handarm couple configs/couple/demo.yaml
    """


@main.command(short_help="Evaluate models: DPMI, modes, deflection, criteria, report.")
@click.argument("inputs", nargs=-1, metavar="CONFIG | MODEL...")
@_out_option
@click.option(
    "--grip-force", type=float, default=None, help="Grip force F_G in N (overrides the config)."
)
@click.option(
    "--feed-force", type=float, default=None, help="Static feed force in N (overrides the config)."
)
@click.option("--no-report", is_flag=True, help="Write the data only (results.json, CSVs).")
@_limit_option
@click.option(
    "--fail-on",
    type=click.Choice(["criteria"]),
    default=None,
    help="Exit 1 when any scored result fails a criterion (for CI gates).",
)
def evaluate(
    inputs: tuple[str, ...],
    out_dir: Path | None,
    grip_force: float | None,
    feed_force: float | None,
    no_report: bool,
    limit_texts: tuple[str, ...],
    fail_on: str | None,
) -> None:
    """Evaluate CONFIG, or MODEL files and bundled model ids with the defaults: DPMI, modes,
    static deflection, criteria; write the data and the report.

    \b
    handarm evaluate configs/all.yaml          the paper's evaluation
    handarm evaluate my2mass.yaml gurram-4dof  models with the defaults (every axis, the
                                               bundled band, the paper's Table 2 beside)
    """
    from handarm_cli.studies.config_common import check_overrides
    from handarm_cli.studies.evaluate.config import load_evaluation
    from handarm_cli.studies.evaluate.outputs import write_evaluation
    from handarm_cli.studies.evaluate.run import run_evaluation

    try:
        with _study(limit_texts) as read:
            check_overrides(grip_force, feed_force)
            cfg = load_evaluation(inputs, grip_force, feed_force, out_dir)
            _claim(cfg, read)  # before the work, not after it
            ev = run_evaluation(cfg)
            out = write_evaluation(
                ev, cfg.output_dir, report=None if no_report else _report_writer("evaluate")
            )
    except SpecError as err:
        _fail(err)
    for n in ev.notes:
        _say(f"handarm: note: {n}")
    skipped = ""
    if ev.skipped:
        pairs = count(len(ev.skipped), "model-axis pair")
        skipped = f" ({pairs} not defined by the model, skipped)"
    _say(
        f"evaluated {count(len(ev.results), 'model-axis result')} from "
        f"{count(len(ev.models), 'model')}{skipped} -> {_where(out)}"
    )
    if fail_on == "criteria":
        _gate(ev)


def _gate(ev: Any) -> None:
    """``--fail-on criteria``: name every failing result and exit 1, if there is one."""
    from handarm_cli.studies.evaluate.run import failing_lines

    lines = failing_lines(ev)
    if lines:
        for line in lines:
            click.echo(line, err=True)
        sys.exit(1)


@main.command(short_help="Sweep grip force: DPMI, modes, deflection, criteria.")
@click.argument("inputs", nargs=-1, metavar="CONFIG | MODEL...")
@click.option(
    "--model", "model_refs", multiple=True, help="Model id or file (repeat), without CONFIG."
)
@click.option("--axis", "axes", multiple=True, help="Axis xh, yh or zh (repeat); default: all.")
@click.option(
    "--grip",
    "grip",
    default=None,
    help="Grip forces in N: START:STOP:COUNT (e.g. 5:60:56) or a list (10,25,50).",
)
@click.option("--feed-force", type=float, default=None, help="Static feed force in N.")
@_out_option
@click.option(
    "--csv",
    "csv_mode",
    type=click.Choice(["auto", "always", "never"]),
    default=None,
    help="Tidy DPMI CSV: auto writes it up to 200,000 rows (default: csv of the config, "
    "else auto).",
)
@click.option("--no-report", is_flag=True, help="Write the data only (npz, CSVs).")
@_limit_option
def sweep(
    inputs: tuple[str, ...],
    model_refs: tuple[str, ...],
    axes: tuple[str, ...],
    grip: str | None,
    feed_force: float | None,
    out_dir: Path | None,
    csv_mode: str | None,
    no_report: bool,
    limit_texts: tuple[str, ...],
) -> None:
    """Sweep grip force: DPMI, modes, static deflection and criteria against F_G (Eq. 9).

    \b
    handarm sweep configs/sweeps/gurram.yaml
    handarm sweep gurram-4dof my2mass.yaml --axis xh --grip 5:60:56
    handarm sweep --model gurram-4dof --grip 10,25,50
    """
    from handarm_cli.studies.config_common import check_overrides, study_input
    from handarm_cli.studies.sweep.config import load_sweep_config

    try:
        with _study(limit_texts) as read:
            check_overrides(None, feed_force)
            given = study_input(inputs, "sweep") if inputs else None
            if given is not None and given.config is not None:
                if model_refs or axes or grip:
                    raise SpecError(
                        "command line",
                        "--model/--axis/--grip",
                        "give either CONFIG or --model/--axis/--grip, not both",
                    )
                cfg = load_sweep_config(given.config, out_dir, feed_force, given.document)
            else:
                files = [*(given.models if given else ()), *map(_resolve_model, model_refs)]
                cfg = _sweep_from_options(files, axes, grip, feed_force, out_dir)
            _claim(cfg, read)
            sw, out, notes = _run_sweep(cfg, csv_mode, no_report)
    except SpecError as err:
        _fail(err)
    for n in notes:
        _say(f"handarm: note: {n}")
    _say(
        f"swept {count(len(sw.results), 'model-axis result')} over "
        f"{count(cfg.grip_force_n.size, 'grip force')} x "
        f"{count(cfg.frequency_hz.size, 'frequency', 'frequencies')} -> {_where(out)}"
    )


# where a one-off sweep's options land in its config document, for error messages
_SWEEP_OPTIONS = {"models": "--model", "axes": "--axis", "grip_force_N": "--grip",
                  "feed_force_N": "--feed-force"}  # fmt: skip


def _sweep_from_options(
    files: list[Path],
    axes: tuple[str, ...],
    grip: str | None,
    feed_force: float | None,
    out_dir: Path | None,
) -> Any:
    """The sweep config of model files and ``--axis/--grip``, validated like a config file."""
    from handarm_cli.studies.config_common import bundled_file, one_off_document, one_off_name
    from handarm_cli.studies.sweep.config import parse_grip_option, sweep_config_from_mapping

    if not files:
        raise SpecError(
            "command line",
            "--model",
            "give a sweep config, or model files or bundled model ids (e.g. handarm sweep "
            "gurram-4dof --grip 5:60:56)",
        )
    if grip is None:
        raise SpecError(
            "command line",
            "--grip",
            "models named on the command line need the "
            "grip forces: --grip START:STOP:COUNT or a list (e.g. --grip 5:60:56)",
        )
    g = {"values_N": [float(x) for x in parse_grip_option(grip)]}
    doc = one_off_document(
        files,
        {
            "axes": list(axes) or list(default("axes")),
            "grip_force_N": g,
            "reference": bundled_file(default("command_line_reference")),
        },
        _SWEEP_OPTIONS,
    )
    name = one_off_name("sweep-", files)
    return sweep_config_from_mapping(
        doc, Path.cwd(), name, out_dir or Path.cwd() / "reports" / name, feed_force
    )


def _run_sweep(cfg: Any, csv_mode: str | None, no_report: bool) -> tuple[Any, Path, list[str]]:
    """Run and write a sweep, with a progress bar on a terminal."""
    from handarm_cli.studies.sweep.outputs import write_sweep
    from handarm_cli.studies.sweep.run import run_sweep

    bar = None

    def progress_factory(total: int):
        nonlocal bar
        bar = _progress(total, "grip", "sweep")
        return bar.update

    try:
        sw = run_sweep(cfg, progress_factory)
        out, notes = write_sweep(
            sw, cfg.output_dir, csv_mode or cfg.csv, None if no_report else _report_writer("sweep")
        )
    finally:
        if bar is not None:
            bar.close()
    return sw, out, notes


@main.command("fit", short_help="Fit chains to a target DPMI under constraints.")
@click.argument("config", type=click.Path(path_type=Path))
@_out_option
@click.option(
    "--restarts",
    type=int,
    default=None,
    help="Number of seeds (overrides optimizer.restarts): the spread shows non-uniqueness.",
)
@click.option("--seed", type=int, default=None, help="First seed (overrides optimizer.seed).")
@click.option("--no-report", is_flag=True, help="Write the fitted YAML and fit.json only.")
@_limit_option
def fit_cmd(
    config: Path,
    out_dir: Path | None,
    restarts: int | None,
    seed: int | None,
    no_report: bool,
    limit_texts: tuple[str, ...],
) -> None:
    """Fit chain models to a target DPMI under simulator constraints (Section 3.3).

    Constraints: static deflection under the feed force, smallest and total mass, lowest natural
    frequency. Writes the best model as a model YAML (evaluate accepts it), fit.json with every
    restart, and fit.html / fit.pdf.
    """
    from handarm_cli.studies.fit.config import load_fit_config
    from handarm_cli.studies.fit.outputs import write_fit
    from handarm_cli.studies.fit.run import run_fits

    bar = None
    try:
        with _study(limit_texts) as read:
            cfg = load_fit_config(config, out_dir, restarts, seed)
            _claim(cfg, read)
            bar = _progress(len(cfg.problems) * cfg.restarts, "run", "fit")
            results = run_fits(cfg, bar.update)
            bar.close()
            out = write_fit(cfg, results, None if no_report else _report_writer("fit"))
    except SpecError as err:
        if bar is not None:
            bar.close()
        _fail(err)
    from handarm_cli.formatting import human

    for res in results:
        b = res.best
        if b.feasible:
            binding = ", ".join(m.name for m in b.margins if m.binding) or "none"
            state = f"feasible; binding: {binding}"
        else:
            state = "INFEASIBLE (best compromise); violated: " + ", ".join(
                f"{m.name} by {human(abs(m.margin))} {m.unit}" for m in b.margins if not m.met
            )
        _say(
            f"{res.problem.n_masses}-d.o.f.: objective {human(b.objective)}, {state}; "
            f"{len(res.near)} of {len(res.runs)} restarts near-optimal"
        )
    _say(f"wrote fitted model(s), fit.json and the report -> {_where(out)}")


@main.command("models", short_help="List models: id, axes, d.o.f., source.")
@click.argument(
    "folder", required=False, type=click.Path(file_okay=False, exists=True, path_type=Path)
)
def models_cmd(folder: Path | None) -> None:
    """List the models in FOLDER (default: the bundled library): id, name, axes, d.o.f.,
    source. Files that are not models (configs, bands) are skipped, and named on stderr."""
    from handarm_cli.resources import bundled_model_files
    from handarm_cli.studies.show import library

    files = sorted(folder.glob("*.yaml")) if folder else bundled_model_files()
    try:
        lines, skipped = library(files)
    except SpecError as err:
        _fail(err)
    for line in lines:
        click.echo(line)
    if skipped:
        _say(
            f"handarm: note: skipped {count(len(skipped), 'file')} that "
            f"{'is' if len(skipped) == 1 else 'are'} not a model: {'; '.join(skipped)}"
        )


@main.command(short_help="Show one model: SI parameters, modes, deflection.")
@click.argument("model")
@_default_option("--grip-force", "grip_force", "grip_force_N", "Grip force F_G (N).")
@_default_option("--feed-force", "feed_force", "feed_force_N", "Feed force (N).")
def show(model: str, grip_force: float, feed_force: float) -> None:
    """Show MODEL (a bundled id or a file): SI parameters, modes and static deflection per axis."""
    from handarm_cli.inputs.model_spec import load_model
    from handarm_cli.studies.config_common import check_overrides
    from handarm_cli.studies.show import show_lines

    try:
        check_overrides(grip_force, feed_force)
        m = load_model(_resolve_model(model))
    except SpecError as err:
        _fail(err)
    for line in show_lines(m, grip_force, feed_force):
        click.echo(line)


@main.command(short_help="Print the JSON Schema of an input file kind (default: model).")
@click.argument("kind", required=False, default="model")
@click.option("--list", "list_kinds", is_flag=True, help="Name the file kinds and stop.")
def schema(kind: str, list_kinds: bool) -> None:
    """Print the JSON Schema (draft 2020-12) of input files of KIND, for editors and
    validators; KIND defaults to model. Every input file handarm reads is checked against its
    kind's schema, plus a few rules a schema cannot state (docs/configs.md)."""
    from handarm_cli.inputs.kinds import KINDS
    from handarm_cli.inputs.validate import nearest

    if list_kinds:
        width = max(len(k) for k in KINDS)
        for name, k in KINDS.items():
            click.echo(f"{name.ljust(width)}  {k.summary}" + ("; the default" * (name == "model")))
        return
    if kind not in KINDS:
        near = nearest(kind, list(KINDS))
        guess = f"did you mean {near!r}? " if near else ""
        _fail(SpecError("command line", "KIND", f"unknown kind {kind!r} ({guess}kinds: "
                        f"{', '.join(KINDS)})"))  # fmt: skip
    click.echo(json.dumps(KINDS[kind].schema(), indent=2))


@main.command(short_help="Print every default value with its unit and source.")
@click.option("--limits", "show_limits", is_flag=True, help="Print the upper limits instead.")
def defaults(show_limits: bool) -> None:
    """Print the table of every default value: unit, source (paper, standard or handarm) and
    why (docs/defaults.md is this table); with --limits, the upper limits (docs/safety.md)."""
    from handarm_cli.defaults import limits_table, markdown_table

    click.echo(limits_table() if show_limits else markdown_table(), nl=False)


def _register_commands() -> None:
    from handarm_cli.cli_couple import couple_cmd, design_cmd
    from handarm_cli.cli_reference import reference

    main.add_command(couple_cmd)
    main.add_command(design_cmd)
    main.add_command(reference)


_register_commands()

if __name__ == "__main__":  # pragma: no cover
    main()
