"""The flown presets' tables and headlines, against the flown files and the solver.

The oracle is ``explorer/data/flown/*.json`` read with ``solver.jsonio`` (as ``imu-solve`` reads
it) and solved with the solver's public functions; the page's numbers are parsed from the
markdown the tab shows.  :func:`flown_numbers` is shared with the browser test, which
parses the same tables from the page's text.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import solver
from explorer.scenario.presets import APOLLO13, APOLLO16
from solver import ARCSEC, DEG, accuracy
from solver.jsonio import read_docked, read_options, read_transfer

ROOT = Path(__file__).resolve().parents[1]
APOLLO13_FILE = ROOT / "explorer" / "data" / "flown" / "apollo13_058.json"
APOLLO16_FILE = ROOT / "explorer" / "data" / "flown" / "apollo16_095.json"
N20 = r"(\d{3}\.\d{2})"


def n20(gimbals: np.ndarray) -> np.ndarray:
    """(IGA, MGA, OGA) radians as Noun 20 degrees (OGA, IGA, MGA), 0-360."""
    return np.mod(np.asarray(gimbals)[..., [2, 0, 1]] / DEG, 360.0)


def apollo13_rows(text: str) -> dict[str, list[float]]:
    """{"R1": [csm, houston, transfer, difference], ...} from the page's Apollo 13 table."""
    rows = {}
    for m in re.finditer(
        rf"(R[123]) \(\w+\)\s*\|?\s*{N20}\s*\|?\s*{N20}\s*\|?\s*{N20}\s*\|?\s*([-+]\d+\.\d+)",
        text,
    ):
        rows[m[1]] = [float(m[i]) for i in (2, 3, 4, 5)]
    return rows


def apollo16_rows(text: str) -> dict[str, list[float]]:
    """{GET: [CM R1, R2, R3, LM R1, R2, R3]} from the page's Apollo 16 table."""
    pattern = r"(\d{3}:\d{2}:\d{2})" + (r"\s*\|?\s*" + N20) * 6
    return {m[1]: [float(m[i]) for i in range(2, 8)] for m in re.finditer(pattern, text)}


def check_apollo13(text: str) -> None:
    """The Apollo 13 table shows the file's numbers and the solver's transfer."""
    doc = json.loads(APOLLO13_FILE.read_text())
    kw = read_transfer(doc)
    want = n20(solver.transfer_lm_gimbals(kw.csm_gimbals, docking_index=kw.docking_index))
    rows = apollo13_rows(text)
    assert sorted(rows) == ["R1", "R2", "R3"], text
    got = np.array([rows[k] for k in ("R1", "R2", "R3")])
    np.testing.assert_allclose(got[:, 0], doc["about"]["csm_read_n20"], atol=1e-9)
    np.testing.assert_allclose(got[:, 1], doc["about"]["lm_entered_n20"], atol=1e-9)
    np.testing.assert_allclose(got[:, 2], want, atol=0.005 + 1e-9)
    diff = (want - np.array(doc["about"]["lm_entered_n20"]) + 180.0) % 360.0 - 180.0
    np.testing.assert_allclose(got[:, 3], diff, atol=0.005 + 1e-9)


def check_apollo16(text: str) -> None:
    """Both pairs of readings at the transcript's 0.01 deg, and the predicted error."""
    doc = json.loads(APOLLO16_FILE.read_text())
    rows = apollo16_rows(text)
    assert list(rows) == doc["about"]["get"], text
    for j, get in enumerate(doc["about"]["get"]):
        np.testing.assert_array_equal(
            rows[get], doc["csm_gimbals_deg"][j] + doc["lm_gimbals_deg"][j]
        )
    kw = read_docked(doc)
    pred = accuracy.predicted_docked_error(
        kw.csm_gimbals,
        kw.lm_gimbals,
        mode=kw.mode,
        x_axis_attitude=kw.x_axis_attitude,
        noise="cdu",
    )
    sol = solver.docked_torquing_angles(
        kw.csm_gimbals, kw.lm_gimbals, mode=kw.mode, x_axis_attitude=kw.x_axis_attitude
    )
    m = re.search(
        r"phi = ([\d.]+) deg between the readings, .*predicted error is (\d+) arcsec", text
    )
    assert m, text
    assert float(m[1]) == pytest.approx(float(sol.phi1) / DEG, abs=0.05)
    assert int(m[2]) == round(float(pred.total) / ARCSEC)
    assert read_options(doc).docking_index == pytest.approx(-3.5 * DEG)
    assert "docking index -3.5 deg as read" in text


def test_apollo13_table_is_houstons_read_up_beside_the_transfer(session):
    session.panel.preset.value = APOLLO13
    assert session.wait_idle()
    text = session.panel.preset_text.content
    check_apollo13(text)
    assert "Attitudes 2 and 3 are made up" in text
    # What is shown is a simulation that assumes the docking: the headline says so.
    assert "docked exactly as designed" not in session.panel.readout.content
    assert "This simulation docks the vehicles" in session.panel.readout.content


def test_apollo16_tables_show_both_pairs_and_the_predicted_error(session):
    session.panel.preset.value = APOLLO16
    assert session.wait_idle()
    check_apollo16(session.panel.preset_text.content + "\n" + session.panel.readout.content)
    assert "Assumed, not read" in session.panel.preset_text.content


def test_the_parsers_can_fail():
    with pytest.raises(AssertionError):
        check_apollo13("| R1 (OGA) | 355.57 | 302.43 | 302.44 | +0.01 |")
    with pytest.raises(AssertionError):
        check_apollo16("| 095:23:24 | 002.68 | 109.20 | 005.03 | 293.38 | 289.25 | 354.91 |")
