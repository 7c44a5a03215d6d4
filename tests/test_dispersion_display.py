"""The dispersion display at residuals of 100,000 arcsec and more: its columns never run
together, and no percentile reads above the maximum or above 180 deg (648,000 arcsec)."""

from __future__ import annotations

import numpy as np
import pytest

import solver
from solver import ARCSEC, DEG, Method, cli_dispersion
from solver.dispersion import to_json
from solver.tally import RELATIVE_RESOLUTION, Tally

HALF_TURN_ARCSEC = 648_000.0
PLAN = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG


def rows_of(text: str) -> dict[str, list[str]]:
    """The residual table's rows by method, split on whitespace."""
    lines = text.splitlines()
    start = lines.index("RESIDUAL PLATFORM ERROR AFTER TORQUING (ARCSEC)") + 1
    table = {}
    for line in lines[start:]:
        if line.startswith("CHANCE") or line.startswith("  PRED:"):
            break
        name, *cells = line.split()
        table[name] = cells
    return table


def method_json(values: dict[str, float | None], refused: int = 0) -> dict[str, object]:
    return {**values, "refused": {"nonfinite_input": refused} if refused else {}, "exceed": []}


def test_columns_of_six_digit_residuals_never_touch():
    keys = [key for _, key in cli_dispersion.RESIDUAL_COLUMNS]
    # What the report showed run together: 70388.2634599.9649381.6647972.1
    wide = dict(
        zip(keys, [470388.2, 70388.2, 634599.9, 1.0, 2.0, 3.0, 647000.4, 647972.1], strict=True)
    )
    small = dict(zip(keys, [0.1, None, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8], strict=True))
    out = {
        "cases": 10,
        "seed": 1,
        "methods": {"conventional": method_json(wide, 1_234_567), "mode1": method_json(small)},
    }
    text = cli_dispersion.show(out, solver.DispersionProblem(PLAN))
    table = rows_of(text)
    assert table["METHOD"] == [head for head, _ in cli_dispersion.RESIDUAL_COLUMNS] + ["REFUSED"]
    assert [float(c) for c in table["CONVENTIONAL"][:-1]] == list(wide.values())
    assert table["CONVENTIONAL"][-1] == "1,234,567"
    assert table["MODE1"][1] == "--"
    assert [float(c) for i, c in enumerate(table["MODE1"][:-1]) if i != 1] == [
        v for v in small.values() if v is not None
    ]
    # Right-aligned: every column ends where its heading ends.
    lines = text.splitlines()
    head = next(line for line in lines if line.startswith("  METHOD") and "RMS" in line)
    conventional = next(line for line in lines if line.startswith("  CONVENTIONAL"))
    assert len(head) == len(conventional)


@pytest.mark.parametrize("residual", [647_972.1, 647_999.9, 648_000.0, 100_000.0, 3.0])
def test_a_percentile_never_reads_above_the_maximum(residual):
    """One residual in the lower part of its bin: the bin's centre is above it; every
    percentile is the order statistic itself to the bin resolution, and never above it."""
    t = Tally(())
    t.add(np.array([residual]))
    for q in (500, 900, 990, 999):
        p = t.percentile(q)
        assert p <= t.max == residual <= HALF_TURN_ARCSEC
        assert abs(p / residual - 1) <= RELATIVE_RESOLUTION


def test_percentiles_of_residuals_up_to_a_half_turn_against_numpy(rng):
    raw = rng.uniform(0.0, HALF_TURN_ARCSEC, 20_000)
    raw[:5] = [647_972.1, 647_500.0, 646_000.0, 645_000.0, 644_000.0]
    t = Tally(())
    t.add(raw)
    for q in (500, 900, 990, 999):
        exact = np.percentile(raw, q / 10, method="inverted_cdf")
        p = t.percentile(q)
        assert p <= t.max <= HALF_TURN_ARCSEC
        assert abs(p / exact - 1) <= RELATIVE_RESOLUTION


def test_a_study_of_large_residuals_displays_in_columns():
    """The conventional transfer against a 10 deg misalignment and a 10 deg error in the
    docking index: residuals of tens of degrees, a display whose numbers stay apart."""
    problem = solver.DispersionProblem(
        PLAN,
        methods=(Method.CONVENTIONAL,),
        misalignment_sigma=np.full(3, 10 * DEG),
        docking_index_sigma=10 * DEG,
    )
    result = solver.dispersion(problem, cases=20_000, seed=3)
    out = to_json(result)
    m = out["methods"]["conventional"]
    assert m["max_arcsec"] > 100_000  # the regime of the report
    assert m["p50_arcsec"] <= m["p90_arcsec"] <= m["p99_arcsec"] <= m["p999_arcsec"]
    assert m["p999_arcsec"] <= m["max_arcsec"] <= HALF_TURN_ARCSEC
    cells = rows_of(cli_dispersion.show(out, problem))["CONVENTIONAL"]
    assert len(cells) == len(cli_dispersion.RESIDUAL_COLUMNS) + 1
    assert float(cells[-2]) == pytest.approx(m["max_arcsec"], abs=0.05)
    assert m["rms_arcsec"] * ARCSEC == pytest.approx(result.methods[0].rms)
