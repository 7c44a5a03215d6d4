"""Write the example inputs in ``assets/examples/`` from the ground-truth simulator.

Each example is a realistic case with its truth known: readings quantized to
whole CDU counts, small platform and navigation-base misalignments.  Run
``uv run python assets/make_examples.py`` to rewrite the files; the tests
check that the files equal what this script makes and that the CLI recovers
the truth from them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from solver import DEG, smnb, torquing_matrix
from solver import simulate as sim
from solver.jsonio import docked_input
from solver.rotations import rotation_from_vector

HERE = Path(__file__).resolve().parent / "examples"


def _refsmmat(gimbals_deg: tuple[float, float, float]) -> np.ndarray:
    """A REFSMMAT given by three angles (a readable way to write a rotation)."""
    return smnb(np.array(gimbals_deg) * DEG)


def _round(m: np.ndarray) -> np.ndarray:
    """A rotation matrix written to 12 digits, re-orthonormalized so it stays valid."""
    u, _, vt = np.linalg.svd(np.round(m, 12))
    return np.round(u @ vt, 12)


def examples() -> dict[str, tuple[dict[str, Any], dict[str, Any]]]:
    """``{file name: (input document, truth)}``; the truth is in degrees."""
    refsmmat_csm = _round(_refsmmat((21.0, -9.5, 137.0)))
    # The LM platform is off the CSM's by a couple of degrees (its own coarse alignment).
    refsmmat_lm = _round(torquing_matrix(np.array([1.2, -2.3, 0.7]) * DEG) @ refsmmat_csm)
    mis = np.array([0.35, -0.20, 0.55]) * DEG  # navigation-base misalignment, LM NB axes
    start = sim.nav_base_attitudes(np.array([12.0, 8.0, 35.0]) * DEG, refsmmat_csm)
    axes = np.array([[0.0, 0.0, 1.0], [0.6, 0.8, 0.0]])  # inertial, 90 deg apart
    attitudes = sim.maneuver(start, axes, np.array([55.0, 50.0]) * DEG)
    out: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {}

    r = sim.simulate_docked(
        attitudes,
        refsmmat_csm=refsmmat_csm,
        refsmmat_lm=refsmmat_lm,
        misalignment=mis,
        docking_index=0.0,
        quantize_readings=True,
    )
    out["docked_mode1.json"] = (
        _rounded(docked_input(r.csm_gimbals, r.lm_gimbals, mode=1)),
        {
            "torquing_deg": (r.true_torquing / DEG).tolist(),
            "phi1_deg": 55.0,
            "phi2_deg": 50.0,
            "theta_deg": 90.0,
        },
    )

    # Mode 2 assumes the X axes antiparallel, so this example has no misalignment.
    r2 = sim.simulate_docked(
        attitudes[:2],
        refsmmat_csm=refsmmat_csm,
        refsmmat_lm=refsmmat_lm,
        docking_index=0.0,
        quantize_readings=True,
    )
    out["docked_mode2.json"] = (
        _rounded(docked_input(r2.csm_gimbals, r2.lm_gimbals, mode=2, x_axis_attitude=1)),
        {"torquing_deg": (r2.true_torquing / DEG).tolist(), "phi1_deg": 55.0},
    )

    # The REFSMMAT option: torque the LM to a landing-site REFSMMAT, not to the CSM's.
    desired = _round(_refsmmat((-40.0, 15.0, 80.0)))
    r3 = sim.simulate_docked(
        attitudes,
        refsmmat_csm=refsmmat_csm,
        refsmmat_lm=refsmmat_lm,
        refsmmat_lm_desired=desired,
        misalignment=mis,
        quantize_readings=True,
    )
    out["docked_refsmmat.json"] = (
        _rounded(
            docked_input(
                r3.csm_gimbals,
                r3.lm_gimbals,
                mode=1,
                refsmmat_csm=refsmmat_csm,
                refsmmat_lm_desired=desired,
            )
        ),
        {"torquing_deg": (r3.true_torquing / DEG).tolist(), "phi1_deg": 55.0, "phi2_deg": 50.0},
    )

    # Least squares: the mode-1 case flown on through two more attitudes (five in all).
    axes5 = np.array([[0.0, 0.0, 1.0], [0.6, 0.8, 0.0], [0.8, -0.6, 0.0], [0.0, 0.6, 0.8]])
    attitudes5 = sim.maneuver(start, axes5, np.array([55.0, 50.0, 60.0, 45.0]) * DEG)
    r5 = sim.simulate_docked(
        attitudes5,
        refsmmat_csm=refsmmat_csm,
        refsmmat_lm=refsmmat_lm,
        misalignment=mis,
        docking_index=0.0,
        quantize_readings=True,
    )
    lsq_doc = _rounded(docked_input(r5.csm_gimbals, r5.lm_gimbals, mode=1))
    lsq_doc["mode"] = "lsq"
    out["docked_lsq.json"] = (
        lsq_doc,
        {
            "torquing_deg": (r5.true_torquing / DEG).tolist(),
            "phi_deg": [55.0, 50.0, 60.0, 45.0],
        },
    )

    # Two stars of the Apollo catalog: 01 Alpheratz and 41 (decimal 33) Dabih, 70 deg apart.
    catalog = np.loadtxt(
        Path(__file__).resolve().parents[1] / "explorer" / "data" / "apollo_stars.csv",
        delimiter=",",
        skiprows=1,
        usecols=(3, 4, 5),
    )
    stars_ref = catalog[[0, 32]]
    present = _round(rotation_from_vector(np.array([0.12, -0.25, 0.08]) * DEG) @ refsmmat_csm)
    sighted = sim.simulate_stars(stars_ref, present)
    out["stars.json"] = (
        {
            "stars_present": np.round(sighted, 12).tolist(),
            "stars_reference": stars_ref.tolist(),
            "m_r_ds": refsmmat_csm.tolist(),
        },
        {"torquing_deg": (sim.true_torquing_angles(present, refsmmat_csm) / DEG).tolist()},
    )

    out["transfer.json"] = (
        {"csm_gimbals_deg": [12.0, 8.0, 35.0], "docking_index_deg": 0.0},
        {"lm_gimbals_deg": [192.0, -8.0, 265.0]},  # Tindall: IGA + 180, -MGA, 300 - OGA
    )
    # The maneuver planner, from the same start as the transfer example: the truth is the
    # start itself and the LM's angles there by the Tindall relations.
    out["plan.json"] = (
        {
            "csm_gimbals_deg": [12.0, 8.0, 35.0],
            "attitudes": 3,
            "mode": 1,
            "max_mga_deg": 70.0,
            "docking_index_deg": 0.0,
        },
        {"csm_gimbals_deg_start": [12.0, 8.0, 35.0], "lm_gimbals_deg_start": [192.0, -8.0, 265.0]},
    )
    return out


CDU_DEG = 360.0 / 2**15  # exact in binary, so whole counts print exactly


def _rounded(doc: dict[str, Any]) -> dict[str, Any]:
    """Quantized readings written as exact whole CDU counts (radians -> degrees rounds)."""
    out = dict(doc)
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        counts = np.round(np.asarray(out[key]) / CDU_DEG)
        assert np.allclose(counts * CDU_DEG, out[key], atol=1e-9)
        out[key] = (counts * CDU_DEG).tolist()
    return out


def dumps(doc: dict[str, Any]) -> str:
    """JSON with one row of numbers a line, so a matrix reads as a matrix."""
    parts = []
    for key, value in doc.items():
        if isinstance(value, list) and value and isinstance(value[0], list):
            rows = ",\n".join(f"    {json.dumps(row)}" for row in value)
            parts.append(f"  {json.dumps(key)}: [\n{rows}\n  ]")
        else:
            parts.append(f"  {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def main() -> None:
    HERE.mkdir(exist_ok=True)
    for name, (doc, _) in examples().items():
        (HERE / name).write_text(dumps(doc))
        print(f"wrote {HERE / name}")


if __name__ == "__main__":
    main()
