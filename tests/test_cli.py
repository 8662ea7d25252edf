import json
import subprocess
import sys

import pytest

import ctrlfric as cf
from ctrlfric.cli import main

PAPER = ["design", "--masses", "80", "100", "--springs", "111111.1111", "--static", "137",
         "--coulomb", "111", "--umax", "500"]


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_design_json_fields(capsys):
    code, out, _ = run(PAPER + ["--distance", "0.1", "--samples", "200", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    for key in ("tf", "dt", "num_samples", "u", "u_equivalent", "lp_solves", "design_seconds",
                "final_state_error", "residual_energy", "switch_times", "pulses"):
        assert key in data
    assert data["num_samples"] == 200 and len(data["u"]) == 200 and len(data["u_equivalent"]) == 200
    assert data["dt"] * 200 == pytest.approx(data["tf"])
    assert len(data["switch_times"]) == 3


def test_design_summary_positive(capsys):
    code, out, _ = run(PAPER + ["--distance", "0.001", "--samples", "200", "--positive"], capsys)
    assert code == 0 and "t_f =" in out and "switch times" in out


@pytest.mark.parametrize("extra, match", [
    (["--distance", "0.1", "--umax", "50"], "never break away"),
    (["--distance", "0.1", "--samples", "1"], "at least 2"),
    (["--distance", "0.1", "--static", "10"], "Coulomb"),
])
def test_bad_input_one_line_error(capsys, extra, match):
    code, out, err = run(PAPER + extra, capsys)
    assert code == 2 and out == ""
    assert match in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_python_dash_m(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ctrlfric", "design", "--masses", "1", "1",
                           "--springs", "1", "--umax", "1", "--distance", "1", "--samples",
                           "100", "--json"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["tf"] == pytest.approx(4.2179, abs=0.03)


def test_paper_command_writes_figures(tmp_path, capsys):
    code, out, _ = run(["paper", "--out", str(tmp_path), "--samples", "150"], capsys)
    assert code == 0
    assert len(list(tmp_path.glob("*.png"))) == 5
    assert "Figure 3" in out and "Figure 9" in out


def test_design_json_refined(capsys):
    code, out, _ = run(["design", "--masses", "1", "1", "--springs", "1", "--umax", "1",
                        "--distance", "1", "--samples", "80", "--json"], capsys)
    data = json.loads(out)
    assert code == 0
    ref = data["refined"]
    assert ref["switch_times"] == pytest.approx([1.0026784, 2.1089333, 3.2151881], abs=1e-6)
    assert ref["tf"] == pytest.approx(4.2178665, abs=1e-6) and ref["tf"] <= data["tf"]
    assert data["pulses"][0]["start"] == 0 and data["pulses"][0]["amplitude"] == pytest.approx(1)


def test_baseline_json(capsys):
    code, out, _ = run(["baseline", "--masses", "80", "100", "--coulomb", "111", "--force",
                        "500", "--distance", "0.001", "--json"], capsys)
    data = json.loads(out)
    tp = (2 * 0.001 * 180 * 111 / (500 * 389)) ** 0.5
    assert code == 0 and data["pulse_width"] == pytest.approx(tp)
    assert data["stop_time"] == pytest.approx(tp * 500 / 111)


def test_baseline_bad_force(capsys):
    code, out, err = run(["baseline", "--masses", "80", "100", "--coulomb", "111", "--force",
                          "50", "--distance", "0.001"], capsys)
    assert code == 2 and "exceed the Coulomb" in err


def test_map_writes_plot(tmp_path, capsys):
    png = tmp_path / "map.png"
    code, out, _ = run(["map", "--masses", "80", "100", "--springs", "111111.1111", "--static",
                        "137", "--coulomb", "111", "--umax", "500", "--points", "3",
                        "--samples", "80", "--out", str(png)], capsys)
    assert code == 0 and png.exists() and "region" in out


def test_missing_springs_is_a_clean_error(capsys):
    code, out, err = run(["design", "--masses", "1", "1", "--umax", "1", "--distance", "1"],
                         capsys)
    assert code == 2 and "--springs is required" in err and "Traceback" not in err


def test_single_mass_design(capsys):
    code, out, _ = run(["design", "--masses", "2", "--umax", "1", "--static", "0.3",
                        "--coulomb", "0.2", "--distance", "0.5", "--samples", "60", "--json"],
                       capsys)
    data = json.loads(out)
    assert code == 0 and data["residual_energy"] < 1e-6


def test_actuated_is_the_same_zero_based_index_as_the_api(capsys):
    args = ["design", "--masses", "1", "2", "--springs", "5", "--umax", "1", "--distance",
            "1", "--samples", "80", "--no-refine", "--json"]
    code, out, _ = run(args + ["--actuated", "1"], capsys)
    assert code == 0
    sys_ = cf.mass_spring_chain([1, 2], 5, actuated=1)
    res = cf.design_rest_to_rest(sys_, [1, 1, 0, 0], umax=1, num_samples=80)
    assert json.loads(out)["tf"] == pytest.approx(res.tf, rel=1e-9)
    assert run(args + ["--actuated", "2"], capsys)[0] == 2  # two masses: indices 0 and 1


def test_a_closed_pipe_is_not_a_traceback():
    # the reader ('true') exits before the design is printed: every write hits a closed pipe
    proc = subprocess.run(f"{sys.executable} -m ctrlfric design --masses 1 1 --springs 1 "
                          "--umax 1 --distance 1 --samples 60 | true", shell=True,
                          capture_output=True, text=True, timeout=120)
    assert proc.stderr == ""


# ---- polish: version, help, aliases, output paths checked first ------------------

def test_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0 and capsys.readouterr().out.strip() == f"ctrlfric {cf.__version__}"


@pytest.mark.parametrize("command", ["design", "baseline", "map", "paper"])
def test_every_subcommand_has_examples_and_every_option_help(command, capsys):
    from ctrlfric.cli import _parser

    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = capsys.readouterr().out
    assert "examples:" in text and f"ctrlfric {command}" in text.split("examples:")[1]
    sub = next(a for a in _parser()._actions if a.dest == "command").choices[command]
    for action in sub._actions:
        assert action.help, f"{command} {action.option_strings} has no help"
    # every example of the epilog parses
    for line in text.split("examples:")[1].splitlines():
        if line.strip().startswith("ctrlfric "):
            _parser().parse_args(line.split()[1:])


def test_one_spelling_for_the_force_and_the_sample_count(capsys):
    code, out, _ = run(["baseline", "--masses", "80", "100", "--coulomb", "111", "--umax", "500",
                        "--distance", "0.001", "--json"], capsys)
    assert code == 0 and json.loads(out)["units"]["pulse_width"] == "s"
    code, out, _ = run(["design", "--masses", "1", "--force", "1", "--distance", "1",
                        "--num-samples", "40", "--json", "--no-refine"], capsys)
    assert code == 0 and json.loads(out)["num_samples"] == 40


def test_bad_output_paths_fail_before_any_design(tmp_path, capsys, monkeypatch):
    import ctrlfric.cli as cli

    def no_work(*args, **kwargs):
        raise AssertionError("the sweep ran before the output path was checked")

    monkeypatch.setattr(cli, "switching_map", no_work)
    monkeypatch.setattr(cli, "design_rest_to_rest", no_work)
    plant = PAPER[1:]
    for argv, match in [
        (["map"] + plant + ["--out", str(tmp_path / "no" / "map.png")], "does not exist"),
        (["map"] + plant + ["--out", str(tmp_path)], "is a folder"),
        (["map"] + plant + ["--out", str(tmp_path / "map.pdf")], "must end in .png"),
        (["map"] + plant + ["--csv", str(tmp_path / "no" / "m.csv")], "does not exist"),
        (["design"] + plant + ["--distance", "0.1", "--csv", str(tmp_path / "no" / "p.csv")],
         "does not exist"),
    ]:
        code, out, err = run(argv, capsys)
        assert code == 2 and match in err and len(err.strip().splitlines()) == 1, err
    existing = tmp_path / "file.txt"
    existing.write_text("")
    code, _, err = run(["paper", "--out", str(existing)], capsys)
    assert code == 2 and "is a file" in err and "Traceback" not in err


@pytest.mark.parametrize("extra, match", [(["--dmin", "0"], "--dmin must be a positive"),
                                          (["--dmax", "1e-5"], "must be larger than --dmin"),
                                          (["--points", "0"], "at least 1")])
def test_map_ranges_are_checked_without_numpy_warnings(extra, match, capsys):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, _, err = run(["map"] + PAPER[1:] + extra, capsys)
    assert code == 2 and match in err and "RuntimeWarning" not in err


def test_positive_pulses_without_friction_say_what_stops_the_body(capsys):
    code, _, err = run(["design", "--masses", "1", "1", "--springs", "1", "--umax", "1",
                        "--distance", "1", "--positive", "--samples", "40"], capsys)
    assert code == 4 and "Friction is what stops positive pulses" in err


def test_design_period_and_csv(tmp_path, capsys):
    path = tmp_path / "servo.csv"
    code, out, _ = run(["design", "--masses", "1", "--umax", "1", "--distance", "1",
                        "--samples", "40", "--period", "0.25", "--csv", str(path), "--json"],
                       capsys)
    data = json.loads(out)
    assert code == 0 and data["quantized"]["success"]
    assert data["quantized"]["switch_times"] == pytest.approx([1.0])
    assert path.read_text().splitlines()[0] == "tick,t [s],u [N]"
    assert [line.split(",")[0] for line in path.read_text().splitlines()[1:]] == ["0", "4", "8"]


def test_map_and_paper_json(capsys, tmp_path):
    code, out, _ = run(["map"] + PAPER[1:] + ["--points", "2", "--samples", "100", "--json",
                                               "--quiet", "--csv", str(tmp_path / "m.csv")],
                       capsys)
    data = json.loads(out)
    assert code == 0 and data["regions"] == ["I", "III"] and data["units"]["distances"] == "m"
    assert (tmp_path / "m.csv").read_text().startswith("d [m],region,t_f [s]")
    code, out, err = run(["paper", "--json", "--samples", "150", "--quiet"], capsys)
    data = json.loads(out)
    assert code == 0 and err == ""
    assert [d["figure"] for d in data["designs"]][0] == "Figure 3"
    assert data["units"]["tf"] == "s"
