"""``--json`` writes numbers rounded to what float64 input justifies: 12 significant digits,
so a round trip through radians prints ``12.0``, not ``12.000000000000002``."""

from __future__ import annotations

import io
import json
import re

import pytest
from helpers.cli import run

from solver import cli_base, examples

NOISE = re.compile(r"\d\.\d*(?:0{6,}|9{6,})\d")
"""A float with a run of six zeros or nines before its last digit: round-off printed."""


@pytest.mark.parametrize("example", examples.EXAMPLES, ids=lambda e: e.name)
def test_no_json_number_shows_round_off(capsys, monkeypatch, example):
    monkeypatch.setattr("sys.stdin", io.StringIO(examples.read(example.name)))
    status, out, _ = run(capsys, example.command, "-", "--json")
    assert status == 0
    assert not NOISE.findall(out), NOISE.findall(out)


def test_the_plan_starts_where_it_was_asked_to(capsys, monkeypatch):
    doc = json.loads(examples.read("plan"))
    monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps(doc)))
    status, out, _ = run(capsys, "plan", "-", "--json")
    assert status == 0
    assert json.loads(out)["csm_gimbals_deg"][0] == doc["csm_gimbals_deg"] == [12.0, 8.0, 35.0]
    assert "12.000000000000002" not in out and "34.99999999999997" not in out


def test_rounding_keeps_twelve_significant_digits():
    assert cli_base.rounded(12.000000000000002) == 12.0
    assert cli_base.rounded(261.5688171037479) == 261.568817104
    assert cli_base.rounded({"a": [1e-20 / 3, 7, None, "x"]}) == {
        "a": [3.33333333333e-21, 7, None, "x"]
    }
    assert cli_base.rounded(float("inf")) == float("inf")
