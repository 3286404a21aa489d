"""Hostile input (issue 9): every command refuses it in one line, exit 2, writing nothing.

Each case of the issue, and the classes found beyond it, is run through the command that
reads it (``evaluate``, ``sweep``, ``fit``, ``show``, ``models``, ``reference build|check``,
``schema``, ``defaults``) on files written into ``tmp_path``; :func:`hostile.refused` checks
the one-line rule and that the line names the file or option at fault, and the folder the
run happens in is compared, entry by entry and byte by byte, before and after
(:func:`hostile.assert_refused_untouched`). Positive controls show the same commands accept
the same inputs when they are fine, so that a refusal is not just any exit status 2.

Resource cases (bombs, huge grids) run in a subprocess under a memory limit:
tests/test_hostile_resources.py. The output-folder protocol: tests/test_output_protocol.py;
concurrent runs and signals: tests/test_concurrency.py.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hostile import (
    CHAIN,
    CONFIGS,
    EVALUATE,
    FIT,
    GRIP_CHAIN,
    REFERENCE,
    SWEEP,
    assert_refused_untouched,
    invoke,
    once,
    refused,
    tree,
    write,
)

BIG = "1" * 400  # a 400-digit integer


def _setup(tmp_path: Path, model: str = CHAIN, **files: str) -> None:
    write(tmp_path, "model.yaml", model)
    for name, text in files.items():
        write(tmp_path, name.replace("__", "."), text)


# ---------------------------------------------------------------------------------------------
# Positive controls: the base inputs are accepted
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["evaluate", "e.yaml", "--out", "out", "--no-report"],
        ["sweep", "s.yaml", "--out", "out", "--no-report"],
        ["fit", "f.yaml", "--out", "out", "--no-report"],
        ["show", "./model.yaml"],
        ["reference", "check", "r.yaml"],
    ],
    ids=lambda a: a[0] if a[0] != "reference" else "reference-check",
)
def test_the_base_inputs_are_fine(tmp_path, args):
    _setup(tmp_path, e__yaml=EVALUATE, s__yaml=SWEEP, f__yaml=FIT, r__yaml=REFERENCE)
    res = invoke(args, tmp_path)
    assert res.exit_code == 0, (res.stderr, repr(res.exception))


# ---------------------------------------------------------------------------------------------
# Identifiers that name files
# ---------------------------------------------------------------------------------------------


def _figure(fid: str) -> str:
    return EVALUATE + f"figures:\n  - {{id: {fid}, title: t, axis: xh, models: [test-chain]}}\n"


@pytest.mark.parametrize(
    "fid,words",
    [
        ("../../../x", ["figures[0].id", "does not match"]),
        ("static-deflection", ["figures[0].id", "is taken", "draws itself"]),
        ("a" * 300, ["figures[0].id", "300 characters", "at most 64"]),
        ('"t1\\n"', ["figures[0].id", "does not match"]),  # '$' must not match before '\n'
        (".hidden", ["figures[0].id", "does not match"]),
        ("Fig2", ["figures[0].id", "does not match"]),
        ('"a/b"', ["figures[0].id", "does not match"]),
    ],
    ids=["climbs-out", "built-in-name", "300-chars", "final-newline", "hidden", "upper", "slash"],
)
def test_figure_ids_are_file_names(tmp_path, fid, words):
    deep = tmp_path / "a" / "b" / "c"
    deep.mkdir(parents=True)
    _setup(tmp_path, e__yaml=_figure(fid))
    assert_refused_untouched(
        tmp_path, ["evaluate", str(tmp_path / "e.yaml"), "--out", "out"], "e.yaml", *words, cwd=deep
    )


def test_a_good_figure_id_is_written_inside_the_output(tmp_path):
    _setup(tmp_path, e__yaml=_figure("fig-2.a_b"))
    res = invoke(["evaluate", "e.yaml", "--out", "out"], tmp_path)
    assert res.exit_code == 0, res.stderr
    assert (tmp_path / "out" / "figures" / "fig-2.a_b.svg").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e.yaml", "model.yaml", "out"]


@pytest.mark.parametrize(
    "mid,words",
    [
        ('"m1\\n"', ["id", "does not match"]),
        ("../../x", ["id", "does not match"]),
        ("m" * 65, ["id", "65 characters"]),
    ],
    ids=["final-newline", "climbs-out", "65-chars"],
)
def test_model_ids_are_file_names(tmp_path, mid, words):
    _setup(tmp_path, once(CHAIN, "id: test-chain", f"id: {mid}"), e__yaml=EVALUATE)
    assert_refused_untouched(tmp_path, ["evaluate", "e.yaml", "--out", "out"], "model.yaml", *words)


def test_repeated_structure_sizes_would_write_one_file_twice(tmp_path):
    _setup(tmp_path, f__yaml=once(FIT, "n_masses: 2", "n_masses: [2, 2]"))
    assert_refused_untouched(
        tmp_path, ["fit", "f.yaml", "--out", "out"], "f.yaml", "structure.n_masses", "duplicate"
    )


# ---------------------------------------------------------------------------------------------
# Bytes and keys a YAML or CSV file should not hold
# ---------------------------------------------------------------------------------------------

_MODEL_FAULTS = {
    "nul-byte": (CHAIN.encode().replace(b"A three", b"A \x00three"), ["NUL byte"]),
    "list-key": (once(CHAIN, "name:", "[1, 2]: 3\nname:"), ["a key must be a name", "a list"]),
    "mapping-key": (once(CHAIN, "name:", "? {a: 1}\n: 3\nname:"), ["a mapping"]),
    "number-key": (once(CHAIN, "name:", "1: 3\nname:"), ["a key must be a name", "number"]),
    "bool-key": (once(CHAIN, "name:", "yes: 3\nname:"), ["a key must be a name", "true or false"]),
    "null-key": (once(CHAIN, "name:", "null: 3\nname:"), ["a key must be a name", "null"]),
    "control-char": (CHAIN.encode().replace(b"A three", b"A \x01three"), ["U+0001"]),
    "latin-1": (CHAIN.encode().replace(b"A three", b"A caf\xe9 three"), ["not a UTF-8", "0xe9"]),
    "400-digit-mass": (once(CHAIN, "[0.0125,", f"[{BIG},"), ["integer", "400 digits"]),
    "1e400-mass": (once(CHAIN, "[0.0125,", "[1e400,"), ["1e400", "beyond double precision"]),
    "1e308-stiffness": (once(CHAIN, "[101,", "[1e308,"), ["stiffness[0]", "magnitude"]),
    "1e308-damping": (once(CHAIN, "[209,", "[1e308,"), ["damping[0]", "magnitude"]),
    "1e308-mass": (once(CHAIN, "[0.0125,", "[1e308,"), ["mass[0]", "magnitude"]),
    "denormal-mass": (once(CHAIN, "[0.0125,", "[1e-320,"), ["mass[0]", "magnitude"]),
    "python-tag": (once(CHAIN, "name: A", "name: !!python/object:os.system A"), ["malformed"]),
    "two-documents": (CHAIN + "---\nid: other\n", ["malformed", "single document"]),
    "10000-masses": (
        once(CHAIN, "mass: [0.0125, 0.281, 2.3]", "mass: [" + ", ".join(["1"] * 10000) + "]"),
        ["axes.xh.mass", "at most 100"],
    ),
}


@pytest.mark.parametrize("case", list(_MODEL_FAULTS))
def test_bad_model_file_for_show(tmp_path, case):
    text, words = _MODEL_FAULTS[case]
    write(tmp_path, "model.yaml", text)
    assert_refused_untouched(tmp_path, ["show", "./model.yaml"], "model.yaml", *words)


@pytest.mark.parametrize("case", ["nul-byte", "list-key", "400-digit-mass", "1e308-stiffness"])
def test_bad_model_file_for_every_reader(tmp_path, case):
    text, words = _MODEL_FAULTS[case]
    write(tmp_path, "model.yaml", text)
    _setup(tmp_path, text, e__yaml=EVALUATE, s__yaml=SWEEP, f__yaml=FIT)
    write(tmp_path / "lib", "model.yaml", text)
    for args in (
        ["evaluate", "e.yaml", "--out", "out"],
        ["sweep", "s.yaml", "--out", "out"],
        ["fit", "f.yaml", "--out", "out"],
        ["models", "lib"],
        ["reference", "build", "--model", "./model.yaml", "--out", "band.yaml"],
    ):
        assert_refused_untouched(tmp_path, args, "model.yaml", *words)


def test_the_accepted_yaml_is_unchanged(tmp_path):
    """Positive controls: a byte-order mark, merge keys and an alias well within the budget."""
    write(tmp_path, "bom.yaml", "\ufeff" + CHAIN)
    assert invoke(["show", "./bom.yaml"], tmp_path).exit_code == 0
    shared = once(CHAIN, "stiffness: [101, 11.5, 1.33]", "stiffness: &k [101, 11.5, 1.33]")
    shared = shared.replace("damping: [209, 65.3, 70]", "damping: *k")
    write(tmp_path, "alias.yaml", shared)
    res = invoke(["show", "./alias.yaml"], tmp_path)
    assert res.exit_code == 0 and "c3 = 1.33 " in res.stdout, res.stdout + res.stderr


def test_merge_keys_work(tmp_path):
    text = "u: &u {mass: kg, stiffness: kN/m}\n" + once(
        CHAIN,
        "units: {mass: kg, stiffness: kN/m, damping: N*s/m}",
        "units: {<<: *u, damping: N*s/m}",
    )
    write(tmp_path, "m.yaml", text)
    # the anchor's own key is not a model key: refused as unknown, after the merge was read
    assert_refused_untouched(tmp_path, ["show", "./m.yaml"], "m.yaml", "unknown key 'u'")


@pytest.mark.parametrize(
    "text,words",
    [
        (b"# provenance: p\naxis,frequency_Hz\nxh,1\x00\n", ["NUL byte"]),
        ("# provenance: p\naxis,frequency_Hz\nxh," + "9" * 200_000 + "\n", ["malformed CSV"]),
    ],
    ids=["nul", "huge-field"],
)
def test_bad_csv_band(tmp_path, text, words):
    write(tmp_path, "band.csv", text)
    assert_refused_untouched(tmp_path, ["reference", "check", "band.csv"], "band.csv", *words)


def test_a_csv_band_may_start_with_a_byte_order_mark(tmp_path):
    rows = ["axis,frequency_Hz,modulus_lower_Ns_per_m,modulus_upper_Ns_per_m,phase_lower_deg,"
            "phase_upper_deg", "xh,10,1,2,-10,10", "xh,20,1,2,-10,10"]  # fmt: skip
    write(tmp_path, "band.csv", "\ufeff# provenance: a test band\n" + "\n".join(rows) + "\n")
    res = invoke(["reference", "check", "band.csv"], tmp_path)
    assert res.exit_code == 0 and "xh: 2 rows" in res.stdout, res.stdout + res.stderr


def test_measured_csv_with_a_nul_byte(tmp_path):
    write(tmp_path, "m.csv", b"frequency_Hz,modulus_Ns_per_m,phase_deg\n10,1,\x000\n")
    fit = once(FIT, "target: {model: model.yaml, axis: xh}", "target: {measured: m.csv, axis: xh}")
    _setup(tmp_path, f__yaml=fit)
    assert_refused_untouched(tmp_path, ["fit", "f.yaml", "--out", "o"], "m.csv", "NUL byte")


def test_built_by_must_be_a_mapping(tmp_path):
    start, end = REFERENCE.index("built_by:"), REFERENCE.index("\naxes:")
    write(tmp_path, "r.yaml", REFERENCE[:start] + "built_by: abc" + REFERENCE[end:])
    assert_refused_untouched(tmp_path, ["reference", "check", "r.yaml"], "r.yaml", "built_by")
    _setup(tmp_path, e__yaml=EVALUATE + "reference: r.yaml\n")
    assert_refused_untouched(tmp_path, ["evaluate", "e.yaml", "--out", "o"], "r.yaml", "built_by")


# ---------------------------------------------------------------------------------------------
# Numbers: huge integers, overflowing forces and frequencies, seeds
# ---------------------------------------------------------------------------------------------

_CONFIG_FAULTS = {
    "evaluate-grip-400-digits": ("e", once(EVALUATE, "grip_force_N: 25", f"grip_force_N: {BIG}"),
                                 ["integer", "400 digits"]),
    "evaluate-grip-1e308": ("e", once(EVALUATE, "grip_force_N: 25", "grip_force_N: 1e308"),
                            ["grip_force_N", "limit force_N"]),
    "evaluate-frequencies-400-digits": (
        "e", once(EVALUATE, "{start_Hz: 10, stop_Hz: 500, points: 20}", f"{{values_Hz: [{BIG}]}}"),
        ["integer", "400 digits"]),
    "evaluate-points-400-digits": ("e", once(EVALUATE, "points: 20", f"points: {BIG}"),
                                   ["integer", "400 digits"]),
    "evaluate-frequency-1e308": ("e", once(EVALUATE, "stop_Hz: 500", "stop_Hz: 1e308"),
                                 ["frequency.stop_Hz", "limit frequency_Hz"]),
    "evaluate-101-figures": ("e", EVALUATE + "figures:\n" + "".join(
        f"  - {{id: f{i}, title: t, axis: xh, models: [test-chain]}}\n" for i in range(101)),
        ["figures", "101 figures", "limit figures"]),
    "sweep-grip-400-digits": ("s", once(SWEEP, "stop_N: 60", f"stop_N: {BIG}"),
                              ["integer", "400 digits"]),
    "sweep-grip-1e308": ("s", once(SWEEP, "stop_N: 60", "stop_N: 1e308"),
                         ["grip_force_N.stop_N", "limit force_N"]),
    "sweep-feed-1e308": ("s", SWEEP + "feed_force_N: 1e308\n", ["feed_force_N", "limit force_N"]),
    "fit-seed-400-digits": ("f", once(FIT, "seed: 1", f"seed: {BIG}"), ["integer", "400 digits"]),
    "fit-seed-2^32": ("f", once(FIT, "seed: 1", "seed: 4294967296"),
                      ["optimizer.seed", "<= 4294967295"]),
    "fit-seed-plus-restarts": ("f", once(FIT, "seed: 1, restarts: 1", "seed: 4294967295, "
                                         "restarts: 2"), ["optimizer.seed", "32-bit"]),
    "fit-grip-1e308": ("f", once(FIT, "axis: xh}", "axis: xh, grip_force_N: 1e308}"),
                       ["target.grip_force_N", "limit force_N"]),
    "fit-bounds-1e308": ("f", FIT + "bounds: {stiffness_N_per_m: [100, 1e308]}\n",
                         ["bounds.stiffness_N_per_m[1]", "magnitude"]),
    "fit-weight-1e308": ("f", FIT + "error: {modulus_weight: 1e308}\n",
                         ["error.modulus_weight", "magnitude"]),
    "fit-1001-targets": ("f", once(FIT, "axis: xh}", "axis: xh, grip_force_N: ["
                                   + ", ".join(str(i) for i in range(1001)) + "]}"),
                         ["target.grip_force_N", "1,001 targets", "limit grip_points"]),
}  # fmt: skip

_COMMAND = {"e": "evaluate", "s": "sweep", "f": "fit"}


@pytest.mark.parametrize("case", list(_CONFIG_FAULTS))
def test_bad_numbers_in_configs(tmp_path, case):
    kind, text, words = _CONFIG_FAULTS[case]
    model = GRIP_CHAIN.replace("test-grip", "test-chain")
    _setup(tmp_path, model, **{f"{kind}__yaml": text})
    args = [_COMMAND[kind], f"{kind}.yaml", "--out", "out"]
    assert_refused_untouched(tmp_path, args, f"{kind}.yaml", *words)


@pytest.mark.parametrize(
    "args,words",
    [
        (["evaluate", "e.yaml", "--grip-force", "1e308"], ["--grip-force", "limit force_N"]),
        (["evaluate", "e.yaml", "--feed-force", "1e308"], ["--feed-force", "limit force_N"]),
        (["show", "./model.yaml", "--grip-force", "1e308"], ["--grip-force", "limit force_N"]),
        (["show", "./model.yaml", "--feed-force", "1e308"], ["--feed-force", "limit force_N"]),
        (["sweep", "s.yaml", "--feed-force", "1e308"], ["--feed-force", "limit force_N"]),
        (["sweep", "--model", "./model.yaml", "--grip", "1e308:1e308:1"], ["--grip", "force_N"]),
        (["sweep", "--model", "./model.yaml", "--grip", "nan"], ["--grip", "finite"]),
        (["fit", "f.yaml", "--seed", "4294967296"], ["--seed", "<= 4294967295"]),
        (["fit", "f.yaml", "--seed", BIG], ["--seed"]),
        (["fit", "f.yaml", "--seed", "4294967295", "--restarts", "2"], ["--seed", "32-bit"]),
        (["fit", "f.yaml", "--restarts", "1000000"], ["--restarts", "limit fit_restarts"]),
        (["reference", "build", "--from", "1e6", "--to", "1e7"], ["--from", "frequency_Hz"]),
        (["reference", "build", "--from", "99000", "--to", "100000"], ["--from/--to", "2 one"]),
        (["reference", "build", "--tol", "1e308"], ["--tol", "limit tol"]),
        (["reference", "build", "--tol-deg", "1e308"], ["--tol-deg", "limit tol_deg"]),
        (["reference", "build", "--grip-force", "1e308"], ["--grip-force", "limit force_N"]),
        (["evaluate", "e.yaml", "--limit", "frequency_pionts=5"], ["--limit", "frequency_points"]),
        (["evaluate", "e.yaml", "--limit", "id_length=500"], ["--limit", "is fixed"]),
        (["evaluate", "e.yaml", "--limit", "figures=-1"], ["--limit", "positive"]),
        (["evaluate", "e.yaml", "--limit", "figures"], ["--limit", "NAME=VALUE"]),
        (["evaluate", "e.yaml", "--limit", "figures=2.5"], ["--limit", "whole number"]),
        (["schema", "bad\x1b[2Jkind"], ["KIND", "\\x1b"]),
    ],
)
def test_bad_options(tmp_path, args, words):
    model = GRIP_CHAIN.replace("test-grip", "test-chain")
    _setup(tmp_path, model, e__yaml=EVALUATE, s__yaml=SWEEP, f__yaml=FIT)
    args = [*args, "--out", "out" if args[0] != "reference" else "band.yaml"]
    if args[0] in ("show", "schema"):
        args = args[:-2]
    assert_refused_untouched(tmp_path, args, "command line", *words)


def test_an_output_dir_with_a_nul(tmp_path):
    _setup(tmp_path, e__yaml=EVALUATE + 'output: {dir: "a\\0b"}\n')
    assert_refused_untouched(tmp_path, ["evaluate", "e.yaml"], "e.yaml", "output.dir", "NUL")


def test_a_glob_that_finds_too_many_models(tmp_path):
    for i in range(501):
        write(tmp_path / "lib", f"m{i}.yaml", "not even read\n")
    _setup(tmp_path, e__yaml=once(EVALUATE, "[model.yaml]", '["lib/*.yaml"]'))
    assert_refused_untouched(
        tmp_path, ["evaluate", "e.yaml", "--out", "o"], "e.yaml", "models", "limit models"
    )


def test_a_raised_limit_is_honoured(tmp_path):
    text = once(EVALUATE, "points: 20", "points: 21000")
    _setup(tmp_path, e__yaml=text)
    assert_refused_untouched(
        tmp_path, ["evaluate", "e.yaml", "--out", "o", "--no-report"], "e.yaml", "frequency_points"
    )
    res = invoke(
        ["evaluate", "e.yaml", "--out", "o", "--no-report", "--limit", "frequency_points=21000"],
        tmp_path,
    )
    assert res.exit_code == 0, res.stderr


# ---------------------------------------------------------------------------------------------
# File names and paths
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["evaluate", "sweep", "fit"])
def test_a_config_name_that_is_not_utf8(tmp_path, command):
    text = {"evaluate": EVALUATE, "sweep": SWEEP, "fit": FIT}[command]
    _setup(tmp_path)
    bad = write(tmp_path, b"conf\xff.yaml", text)
    msg = assert_refused_untouched(tmp_path, [command, str(bad), "--out", "o"], "conf\\xff.yaml")
    assert "not printable UTF-8" in msg


def test_a_model_file_name_that_is_not_utf8(tmp_path):
    write(tmp_path, b"m\xff.yaml", CHAIN)
    _setup(tmp_path, e__yaml=once(EVALUATE, "[model.yaml]", '["m*.yaml"]'))
    os.remove(tmp_path / "model.yaml")
    assert_refused_untouched(tmp_path, ["evaluate", "e.yaml", "--out", "o"], "e.yaml", "models[0]")


def test_a_symlink_loop_at_out(tmp_path):
    _setup(tmp_path, e__yaml=EVALUATE)
    os.symlink(tmp_path / "loop2", tmp_path / "loop1")
    os.symlink(tmp_path / "loop1", tmp_path / "loop2")
    assert_refused_untouched(
        tmp_path, ["evaluate", "e.yaml", "--out", "loop1"], "command line", "--out", "loop"
    )


@pytest.mark.parametrize("command", ["evaluate", "sweep", "fit"])
def test_out_is_a_file_or_below_one(tmp_path, command):
    text = {"evaluate": EVALUATE, "sweep": SWEEP, "fit": FIT}[command]
    _setup(tmp_path, c__yaml=text)
    for out in ("model.yaml", "model.yaml/sub"):
        assert_refused_untouched(
            tmp_path, [command, "c.yaml", "--out", out], "command line", "--out"
        )


def test_input_files_that_are_not_regular_files(tmp_path):
    """A FIFO or a device named as a config or model is refused, without blocking."""
    os.mkfifo(tmp_path / "fifo.yaml")
    os.symlink("/dev/zero", tmp_path / "zero.yaml")
    for name in ("fifo.yaml", "zero.yaml"):
        assert_refused_untouched(
            tmp_path, ["evaluate", name, "--out", "o"], name, "not a regular file"
        )
        _setup(tmp_path, e__yaml=once(EVALUATE, "[model.yaml]", f"[model.yaml, {name}]"))
        # as a model: what it is, says the config's check (stat only), before anything reads it
        assert_refused_untouched(
            tmp_path, ["evaluate", "e.yaml", "--out", "o"], "e.yaml", "models[1]",
            "not a regular file",
        )  # fmt: skip


def test_an_oversized_input_file(tmp_path):
    write(tmp_path, "big.yaml", "# " + "x" * 2_000_001 + "\n")
    assert_refused_untouched(tmp_path, ["show", "./big.yaml"], "big.yaml", "input_file_MB")
    res = invoke(["show", "./big.yaml"], tmp_path)
    refused(res, "big.yaml", "larger than 2 MB")
    big_config = write(tmp_path, "e.yaml", EVALUATE + "# " + "x" * 2_000_001 + "\n")
    write(tmp_path, "model.yaml", CHAIN)
    args = ["evaluate", str(big_config), "--out", "o", "--no-report"]
    refused(invoke(args, tmp_path), "e.yaml", "larger than 2 MB")
    res = invoke([*args, "--limit", "input_file_MB=3"], tmp_path)
    assert res.exit_code == 0, res.stderr  # raised for this run


# ---------------------------------------------------------------------------------------------
# What reaches a terminal or a page
# ---------------------------------------------------------------------------------------------


def test_terminal_escapes_in_a_model_are_not_printed_raw(tmp_path):
    write(tmp_path, "m.yaml", once(CHAIN, "name: A three-d.o.f. chain", 'name: "\\e[2J\\a chain"'))
    for args in (["show", "./m.yaml"], ["models", str(tmp_path)]):
        res = invoke(args, tmp_path)
        assert res.exit_code == 0, res.stderr
        assert "\x1b" not in res.stdout and "\x07" not in res.stdout
        assert "\\x1b[2J" in res.stdout


def test_an_error_about_a_name_with_a_newline_is_one_line(tmp_path):
    bad = write(tmp_path, "two\nlines.yaml", "models: []\n")
    res = invoke(["evaluate", str(bad), "--out", "o"], tmp_path)
    msg = refused(res, "two\\nlines.yaml", "models")
    assert "\n" not in msg


def test_markup_in_model_text_is_escaped_in_the_report(tmp_path):
    hostile = "<img src=x onerror=alert(1)>"
    model = once(CHAIN, "name: A three-d.o.f. chain", f'name: "{hostile}"\nshort_name: "{hostile}"')
    _setup(tmp_path, model, e__yaml=_figure("fig1").replace("title: t", f'title: "{hostile}"'))
    res = invoke(["evaluate", "e.yaml", "--out", "out"], tmp_path)
    assert res.exit_code == 0, res.stderr
    html = (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    assert "onerror" in html  # the text is shown ...
    assert "<img src=x" not in html  # ... as text, escaped


# ---------------------------------------------------------------------------------------------
# The commands that take no file
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("args", [["schema", "--list"], ["schema", "fit"], ["defaults"],
                                  ["defaults", "--limits"]])  # fmt: skip
def test_output_to_a_closed_pipe_is_not_a_traceback(tmp_path, args):
    """``handarm schema | head -1``: the reader goes away; handarm stops quietly."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "handarm_cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    proc.stdout.close()  # nobody reads
    _, err = proc.communicate(timeout=30)
    assert b"Traceback" not in err and b"Error" not in err, err
    # click ends quietly with status 1 on a broken pipe; 0 if all fitted in the pipe
    assert proc.returncode in (0, 1), (proc.returncode, err)
    assert tree(tmp_path) == {}


def test_markup_in_a_model_label_is_escaped_in_the_findings(tmp_path):
    """A copy of Mishoe and Suggs with a hostile short name: Table 2's comparison names it in
    the report's findings."""
    hostile = "<img src=x onerror=alert(1)>"
    model = (CONFIGS / "models" / "mishoe-suggs.yaml").read_text(encoding="utf-8")
    lines = [f'short_name: "{hostile}"' if x.startswith("short_name:") else x
             for x in model.splitlines()]  # fmt: skip
    write(tmp_path, "model.yaml", "\n".join(lines) + "\n")
    write(tmp_path, "e.yaml", f"models: [model.yaml]\npaper_table2: {CONFIGS}/paper/table2.yaml\n"
          f"paper_verdicts: {CONFIGS}/paper/verdicts.yaml\nreport: {{pdf: false}}\n"
          "frequency: {start_Hz: 5, stop_Hz: 2000, points: 50}\n")  # fmt: skip
    res = invoke(["evaluate", "e.yaml", "--out", "out"], tmp_path)
    assert res.exit_code == 0, res.stderr
    html = (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    assert "onerror" in html and "<img src=x" not in html
