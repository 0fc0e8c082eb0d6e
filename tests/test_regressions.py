"""Every reproducer of the hostile-input report, exactly as it was run, now gets a clear answer.

Each case ran into a traceback, a hang, a NaN in the output, a numpy warning
or a file left behind; each is now refused in one line (exit 2, nothing
written) or, where the input is fine, answered with files that parse.  The
outcome is classified by the property suite's own checker.
"""

from __future__ import annotations

import time

import pytest
from test_properties import run_and_classify
from typer.testing import CliRunner

from rebo_fold.cli import app

REFUSED = [
    # tracebacks
    "pattern --preset specimen-25 --glue-tab 2.2250738585072014e-308 --out out",
    "pattern --preset specimen-40 --base-side 18.096 --cone-angle 2.2250738585072014e-308 --sides 5 "
    "--format svg,dxf,png,fold --profile print --part outer --out x",
    "preview --cone-angle 5e-324 --views cut-away,isometric --part inner --out y",
    "stiffness --cone-angle 5e-324",
    "build --glue-tab 0 --sides 7 --cone-angle 1e-308 --bed 24x12in --profile print --gap 7.68905 --out out",
    "design --stiffness 879 --stroke 1e99999 --tolerance 6.58 --out out/",
    "trajectory circle --rate 1e308 --speed 7.88",
    "trajectory circle --d 39.222 --rate 3.4e38",
    "stiffness --preset juggler-outer --stacked 9223372036854775808 --plot f.png",
    "stiffness --springs 9223372036854775808 --json",
    "workspace --d 1e20 --order 21 --plot f.png",
    # hangs
    "pattern --perforate 0.01/0.01 --no-glue-marks --out out",
    "pattern --preset specimen-30 --sides 12 --format svg,dxf,png --part both --perforate 0.01/0.01 --out o",
    "build --bed 5000x5000 --profile laser --margin 28.56 --paper letter --out out",
    "juggle --stiffness 1e-09 --separation rest-length",
    # NaN in the output
    "info --layers 15 --glue-tab 2.2250738585072014e-308 --json",
    "build --glue-tab 1e-308 --out out",
    # numpy warnings before the refusal
    "design --stiffness 5e-324 --stroke -0.5 --tolerance 5.436",
    "design --stiffness 1e-308 --stroke -0.5 --tolerance 5.436",
    "design --stiffness 2.2250738585072014e-308 --stroke -0.5 --tolerance 5.436",
    # a file left behind by a refusal
    "workspace --mesh f.txt --plot deep/er/f.PNG",
    # long, silent work: now estimated and refused
    "pattern --sides 64 --layers 1000 --out out",
    "trajectory circle --rate 1e7",
    "juggle --bounces 100000",
    "workspace --order 200 --mesh-resolution 400",
    # messages that misled
    "design --stiffness 1000 --tolerance 150",
    "pattern --preset '' --out out",
]


@pytest.mark.parametrize("command", REFUSED)
def test_reproducer_is_refused_in_one_line(command):
    import shlex

    t = time.perf_counter()
    assert run_and_classify(shlex.split(command)) == "refused"
    assert time.perf_counter() - t < 10.0, "refused from its estimate, not after the work"


def test_a_spec_file_with_nan_or_inf_counts_is_refused(tmp_path):
    for text, flag in (("n_sides = nan\n", "--sides (n_sides)"), ("n_layers = inf\n", "--layers (n_layers)")):
        spec = tmp_path / "s.toml"
        spec.write_text(text)
        res = CliRunner().invoke(app, ["info", "--spec", str(spec)])
        assert res.exit_code == 2 and res.stderr.startswith(f"rebo: error: {flag}: "), res.output


def test_a_file_where_the_folder_goes_is_refused_before_any_work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    res = CliRunner().invoke(app, ["pattern", "--out", "afile/sub"])
    assert res.exit_code == 2 and res.stderr.strip() == ("rebo: error: --out afile/sub: afile is a file, so no folder "
                                                          "can be made below it")


def test_tolerance_is_read_and_shown_in_percent():
    res = CliRunner().invoke(app, ["design", "--stiffness", "1000", "--tolerance", "150"])
    assert "outside (0, 50] %" in res.stderr and "try --tolerance 2" in res.stderr
    res = CliRunner().invoke(app, ["design", "--stiffness", "1000", "--tolerance", "0.5"])
    assert res.exit_code == 0 and "tolerance 0.5%" in res.stdout


def test_refusals_name_the_flag_and_help_shows_switches_as_switches():
    res = CliRunner().invoke(app, ["info", "--cone-angle", "95"])
    assert res.stderr.startswith("rebo: error: --cone-angle: = 95 is outside [1, 89] deg; try --cone-angle 89")
    help_text = CliRunner().invoke(app, ["pattern", "--help"]).output
    force = next(line for line in help_text.splitlines() if "--force" in line)
    assert "<bool>" not in force and "Overwrite" in force


@pytest.mark.parametrize("args,line", [
    (["design"], "rebo: error: --stiffness: is required; try --stiffness 1000"),
    (["trajectory"], "rebo: error: KIND: is required; try rebo trajectory circle"),
])
def test_a_required_input_left_out_is_named_with_what_to_type(args, line):
    # the long property run found `rebo design` without --stiffness printing "rebo: error: --stiffness: "
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 2 and res.stderr.strip() == line
    assert run_and_classify(args) == "refused"


# The fresh-machine audit (issue 17): each reproducer, exactly as reported.
NOT_A_TABLE = ["spring = 5", "spring = 'x'", "spring = []", "spring = [1,2]", "outer = 5\ninner = 5",
               "outer = {}\ninner = 5"]
TOO_DEEP = {"array": "x = " + "[" * 200_000 + "]" * 200_000, "inline": "x = " + "{a = " * 5000 + "1" + "}" * 5000,
            "dotted": ".".join(["a"] * 20_000) + " = 1",
            # refused on the text, before the parser, which took 1.6 GB at 20,000 parts and ~500,000 fit in 1 MiB
            "dotted-1MiB": ".".join(["a"] * 500_000) + " = 1", "header": "[" + ".".join(["a"] * 5000) + "]",
            "quoted": ".".join(['"a"'] * 5000) + " = 1"}


def _spec(tmp_path, text: str) -> str:
    path = tmp_path / "s.toml"
    path.write_text(text + "\n")
    return str(path)


@pytest.mark.parametrize("text", NOT_A_TABLE)
def test_a_spec_table_that_is_not_a_table_is_refused(tmp_path, text):
    assert run_and_classify(["pattern", "--spec", _spec(tmp_path, text), "--out", "o"]) == "refused"


@pytest.mark.parametrize("text", ["robot = 5", "robot = []"])
def test_a_robot_table_that_is_not_a_table_is_refused(tmp_path, text):
    assert run_and_classify(["robot", "--spec", _spec(tmp_path, text), "--out", "o"]) == "refused"


@pytest.mark.parametrize("kind", sorted(TOO_DEEP))
def test_deeply_nested_toml_is_refused_with_the_depth_limit(tmp_path, kind):
    args = ["info", "--spec", _spec(tmp_path, TOO_DEEP[kind])]
    t = time.perf_counter()
    assert run_and_classify(args) == "refused"
    assert time.perf_counter() - t < 5
    assert "nested deeper than 16 levels" in CliRunner().invoke(app, args).stderr


def test_two_names_for_one_value_are_refused(tmp_path):
    args = ["info", "--spec", _spec(tmp_path, "beta = 40\ncone_angle = 41")]
    assert run_and_classify(args) == "refused"
    assert CliRunner().invoke(app, args).stderr.strip() == \
        "rebo: error: --spec: beta and cone_angle both set cone_angle; try keeping one of them"
    outer = "[outer]\na_o = 20\nbase_side = 20\n[inner]\ncone_angle = 25"
    assert "outer.a_o and outer.base_side" in CliRunner().invoke(app, ["info", "--spec", _spec(tmp_path, outer)]).stderr


@pytest.mark.parametrize("command", [
    "design --stiffness 1000 --model physics --level 40",                       # no work bound
    "build --preset juggler --paper a4 --bed 2000x2000 --format tiled",         # the plates' pages not counted
    "stiffness --path-level -1",                                                # accepted without --path
    "stiffness --path-level 3",
    "build --format ''",                                                        # ran the defaults
])
def test_fresh_machine_reproducer_is_refused_before_the_work(command):
    import shlex

    t = time.perf_counter()
    assert run_and_classify(shlex.split(command) + (["--out", "o"] if command.startswith("build") else [])) == \
        "refused"
    assert time.perf_counter() - t < 5.0


def test_a_path_with_a_newline_is_one_line():
    res = CliRunner().invoke(app, ["info", "--spec", "a\nb.toml"])
    assert res.exit_code == 2 and res.stderr.count("\n") == 1 and "a\\nb.toml" in res.stderr


def test_a_spec_that_cannot_be_read_says_read_not_write():
    res = CliRunner().invoke(app, ["info", "--spec", "/proc/self/mem"])
    assert res.exit_code == 1
    assert res.stderr.strip() == "rebo: error: cannot read /proc/self/mem: Input/output error"


@pytest.mark.parametrize("where", ["project", "part", "stem", "material"])
def test_a_name_with_a_trailing_newline_is_refused(tmp_path, where):
    """'$' matches before a final newline: a name of 'rebo\\n' once became a file name with a newline in it."""
    names = {"project": '"rebo"', "part": '"spring"', "stem": '"rebo"', "material": '"paper"'}
    names[where] = names[where][:-1] + '\\n"'
    project = tmp_path / "p.toml"
    project.write_text(f"[project]\nname = {names['project']}\n[output]\nstem = {names['stem']}\n"
                       f"[materials.{names['material']}]\nthickness = 0.2\n"
                       f"[[parts]]\nkind = \"spring\"\npreset = \"juggler\"\nname = {names['part']}\n"
                       f"material = {names['material']}\n")
    res = CliRunner().invoke(app, ["build", str(project), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2, res.output
    assert len(res.stderr.strip().splitlines()) == 1 and "must be 1-64 letters" in res.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("text", ["lab\U0001F600", 'a "quoted" \\ path', "tab\tnew\nline\x7f\x01", "", "ÆØÅ µm"])
def test_a_name_the_toolkit_writes_into_toml_reads_back_the_same(text):
    """rebo calibrate --name 'lab😀' once wrote a surrogate pair escape that TOML refuses."""
    import tomllib

    from rebo_fold.tomlfile import toml_string

    assert tomllib.loads(f"name = {toml_string(text)}")["name"] == text


@pytest.mark.parametrize("content", [
    'beta,k\n"' + "x" * 200_000 + '",1\n',                                  # past the csv module's field limit
    "\0" * 10_000,                                                          # NUL bytes
    "beta,k\n20,1e308\n30,1.5e308\n40,1e308\n",                            # finite, but overflows the fit
    "1" * (2 * 1024 * 1024),                                                # 2 MB: over the size cap
])
def test_a_hostile_calibration_csv_is_one_line_and_no_warning(tmp_path, content):
    import warnings

    (tmp_path / "c.csv").write_text(content)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = CliRunner().invoke(app, ["stiffness", "--calibration", str(tmp_path / "c.csv")])
    assert res.exit_code == 2, res.output
    assert len(res.stderr.strip().splitlines()) == 1 and res.stderr.startswith("rebo: error: --calibration")


@pytest.mark.parametrize("columns", ["99999999", "-5", "wide"])
def test_an_absurd_terminal_width_does_not_pad_the_help(columns):
    res = CliRunner().invoke(app, ["pattern", "--help"], env={"COLUMNS": columns})
    assert res.exit_code == 0 and "--cone-angle" in res.output
    assert len(res.output) < 100_000                       # 99999999 once wrote 500 MB of padded lines
