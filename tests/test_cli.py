"""The command line: outputs, JSON keys, and one-line errors with non-zero exit codes."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from wmds.cli import main


def run_cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_user_error(code, out, err, *words):
    assert code == 1, (code, out, err)
    assert "Traceback" not in err and "Traceback" not in out
    assert err.strip().startswith("error:")
    for w in words:
        assert w in err, err


# ---- design ---------------------------------------------------------------------------------


def test_design_list_and_show(capsys):
    code, out, _ = run_cli(capsys, "design", "list", "--json")
    assert code == 0 and "morpheus" in json.loads(out)["presets"]
    code, out, _ = run_cli(capsys, "design", "show", "full-scale")
    assert code == 0 and "mass_kg = 2604.0" in out and "[F]" in out


def test_design_check_good_and_bad(capsys, tmp_path):
    good = tmp_path / "good.toml"
    good.write_text('extends = "morpheus"\nname = "x"\n')
    code, out, _ = run_cli(capsys, "design", "check", str(good), "--json")
    assert code == 0 and json.loads(out)["valid"] is True
    bad = tmp_path / "bad.toml"
    bad.write_text('extends = "morpheus"\n[platform]\ntriangle_side_m = -1.0\n')
    code, out, err = run_cli(capsys, "design", "check", str(bad))
    assert_user_error(code, out, err, "platform.triangle_side_m", "-1.0", "0.3")


def test_usage_error_exits_2(capsys):
    code, _, _ = run_cli(capsys, "design", "frobnicate")
    assert code == 2


def test_console_script_runs_without_traceback(tmp_path):
    """The installed entry point (python -m wmds) prints user errors on one line."""
    proc = subprocess.run([sys.executable, "-m", "wmds", "design", "check", str(tmp_path / "no.toml")],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and "neither a preset" in proc.stderr
