"""The vehicle-ss command."""

import json
import subprocess
import sys

import numpy as np

import vehicle_ss as vs
from vehicle_ss.cli import main


def test_default_run_prints_both_load_cases(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    for text in ("Tractor-semitrailer, loaded", "Tractor-semitrailer, unloaded", "dynamic load coefficient", "lift-off probability", "RMS driver vertical acceleration", "Natural frequencies", "class C", "ISO 2631-1 weighted"):
        assert text in out


def test_json_matches_the_library(capsys):
    assert main(["--load", "unloaded", "--speed", "60", "--road-class", "B", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert len(payload) == 1
    entry = payload[0]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = vs.random_response(vs.tractor_semitrailer("unloaded"), vs.BandLimitedRoad(vs.iso8608("B")), 60 / 3.6)
    np.testing.assert_allclose(entry["dlc"], r.dlc, rtol=1e-12)
    assert entry["speed_m_s"] == 60 / 3.6
    assert len(entry["modes"]) == 6


def test_bad_input_exits_with_a_message(capsys):
    assert main(["--speed", "0"]) == 2
    assert "speed_kmh must be positive" in capsys.readouterr().err
    assert main(["--roughness=-1e-6"]) == 2
    assert "gd0 must be positive" in capsys.readouterr().err


def test_methods_agree_through_the_cli(capsys):
    main(["--load", "loaded", "--json", "--method", "frequency"])
    freq = json.loads(capsys.readouterr().out)[0]
    main(["--load", "loaded", "--json"])
    exact = json.loads(capsys.readouterr().out)[0]
    np.testing.assert_allclose(freq["dlc"], exact["dlc"], rtol=1e-8)


def test_version_is_written_once_and_shown():
    import importlib.metadata
    import pathlib

    out = subprocess.run([sys.executable, "-m", "vehicle_ss", "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"vehicle-ss {vs.__version__}"
    assert importlib.metadata.version("vehicle-ss") == vs.__version__
    root = pathlib.Path(__file__).resolve().parents[1]
    assert "MIT License" in (root / "LICENSE").read_text()
    assert 'version = "' not in (root / "pyproject.toml").read_text()
