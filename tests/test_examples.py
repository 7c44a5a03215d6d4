"""The example inputs: they are what the generator makes, and the CLI recovers their truth."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from solver import CDU_COUNT, DEG

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("make_examples", ROOT / "assets" / "make_examples.py")
assert spec and spec.loader
make_examples = importlib.util.module_from_spec(spec)
spec.loader.exec_module(make_examples)
EXAMPLES = make_examples.examples()


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_example_file_is_what_the_generator_makes(name):
    doc, _ = EXAMPLES[name]
    on_disk = json.loads((ROOT / "assets" / "examples" / name).read_text())
    assert on_disk == json.loads(json.dumps(doc))


def cli_json(command: str, name: str) -> dict:
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "solver",
            command,
            str(ROOT / "assets" / "examples" / name),
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.mark.parametrize("name", ["docked_mode1.json", "docked_mode2.json", "docked_refsmmat.json"])
def test_docked_examples_recover_the_truth_to_cdu_level(name):
    _doc, truth = EXAMPLES[name]
    out = cli_json("docked", name)
    got = np.array([out["torquing_deg"][k] for k in "xyz"])
    # Readings are whole CDU counts (39.55 arcsec): the answer is good to about a count.
    np.testing.assert_allclose(got, truth["torquing_deg"], atol=2 * CDU_COUNT / DEG)
    assert abs(out["phi1_deg"] - truth["phi1_deg"]) < 2 * CDU_COUNT / DEG
    assert out["warnings"] == []


def test_stars_example_recovers_the_truth():
    _, truth = EXAMPLES["stars.json"]
    out = cli_json("stars", "stars.json")
    np.testing.assert_allclose(
        [out["torquing_deg"][k] for k in "xyz"], truth["torquing_deg"], atol=1e-8
    )


def test_transfer_example_gives_tindall_relations():
    _, truth = EXAMPLES["transfer.json"]
    out = cli_json("transfer", "transfer.json")
    np.testing.assert_allclose(out["lm_gimbals_deg"], truth["lm_gimbals_deg"], atol=1e-9)
