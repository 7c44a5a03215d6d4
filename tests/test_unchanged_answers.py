"""Every answer stays the same across issue 29's batch work: commit 61180c9's code, taken out
of git (``benchmarks/old_code.py``), against today's, on the same inputs and seeds.

- the dispersion study's JSON for a seed, character for character, once the old one's
  numbers are rounded to the 12 significant digits the JSON now carries (issue 28);
- the accuracy study's JSON for a seed, the same way;
- the batch solver on CDU-quantized readings (whole counts, which now take their sines and
  cosines from a table) and on readings that are not whole counts, bit for bit.

``tests/test_reference.py`` holds the solvers to 13a08f6 on readings that are not whole
counts; these are the CDU readings the table serves.  Where the checkout has no history
the old code cannot be had and the tests skip, saying so.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import solver
from solver import DEG
from solver import simulate as sim
from solver.rotations import random_rotations

ROOT = Path(__file__).parents[1]
PLAN = ROOT / "assets" / "examples" / "plan.json"


def _load_old_code() -> ModuleType:
    spec = importlib.util.spec_from_file_location("old_code", ROOT / "benchmarks" / "old_code.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


OLD_CODE = _load_old_code()
OLD = OLD_CODE.BATCH_OLD


@pytest.fixture(scope="module")
def old(tmp_path_factory: pytest.TempPathFactory) -> Path:
    where = tmp_path_factory.mktemp("old-solver")
    if not OLD_CODE.extract(where, OLD):
        pytest.skip(f"no git history with {OLD}: the old code cannot be compared")
    return where


def run(code: Path, *args: str, stdin: str | None = None) -> str:
    """``python -m solver ARGS`` (or ``python -c``) with ``code``'s ``solver`` first on the path."""
    env = {**os.environ, "PYTHONPATH": str(code)}
    p = subprocess.run(
        [sys.executable, *args],
        env=env,
        input=stdin,
        capture_output=True,
        text=True,
        timeout=300,
        cwd=code,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stdout


def twelve_digits(text: str) -> str:
    """The old code's JSON as the CLI now writes it: each float at 12 significant digits
    (``repr`` of the rounded value), everything else as it was."""

    def walk(x: object) -> object:
        if isinstance(x, float):
            return float(f"{x:.12g}")
        if isinstance(x, dict):
            return {k: walk(v) for k, v in x.items()}
        if isinstance(x, list):
            return [walk(v) for v in x]
        return x

    return json.dumps(walk(json.loads(text)), indent=2) + "\n"


@pytest.fixture(scope="module")
def plan_json(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Today's plan of the example (the plan itself is held to 13a08f6 by the reference test)."""
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(run(ROOT, "-m", "solver", "plan", "--json", str(PLAN)))
    return path


@pytest.mark.slow  # two interpreters each
def test_the_dispersion_json_for_a_seed_is_the_old_codes(old: Path, plan_json: Path) -> None:
    args = ("-m", "solver", "dispersion", "--cases", "30000", "--seed", "29", "--json")
    new_out = run(ROOT, *args, str(plan_json))
    old_out = run(old, *args, str(plan_json))
    assert json.loads(new_out)["methods"]["mode1"]["solved"] == 30_000
    assert new_out != old_out, "the old code wrote full-precision floats"
    assert new_out == twelve_digits(old_out)


@pytest.mark.slow
def test_the_accuracy_json_for_a_seed_is_the_old_codes(old: Path) -> None:
    args = ("-m", "solver", "accuracy", "--cases", "20000", "--seed", "29", "--json")
    new_out = run(ROOT, *args)
    old_out = run(old, *args)
    assert new_out == twelve_digits(old_out)
    assert json.loads(new_out)  # a table, not an empty answer


SOLVE = """
import sys
import numpy as np
import solver
assert solver.__file__.startswith(sys.argv[1]), solver.__file__
with np.load(sys.argv[2]) as z:
    csm, lm, rc, rd = z["csm"], z["lm"], z["rc"], z["rd"]
out = {}
for mode, k in ((1, 3), (2, 2)):
    for tag, kw in (("", {}), ("_opt", {"refsmmat_csm": rc, "refsmmat_lm_desired": rd})):
        s = solver.docked_torquing_angles(csm[:, :k], lm[:, :k], mode=mode, on_invalid="nan", **kw)
        for f in ("torquing", "phi1", "theta", "warning_flags", "reason"):
            out[f"{mode}{tag}_{f}"] = getattr(s, f)
np.savez(sys.argv[3], **out)
"""


@pytest.mark.slow
@pytest.mark.parametrize("quantize", [True, False], ids=["CDU counts", "not whole counts"])
def test_the_batch_solver_gives_the_old_codes_bits(
    old: Path, tmp_path: Path, quantize: bool
) -> None:
    rng = np.random.default_rng(29)
    n = 30_000  # several chunks, on every core
    axes = sim.axes_at_angle(rng, rng.uniform(40, 140, n) * DEG, (n,))
    att = sim.maneuver(random_rotations(rng, (n,)), axes, rng.uniform(40, 140, (n, 2)) * DEG)
    r = sim.simulate_docked(
        att,
        refsmmat_csm=random_rotations(rng, (n,)),
        refsmmat_lm=random_rotations(rng, (n,)),
        misalignment=rng.normal(0, 2 * DEG, (n, 3)),
        flex=rng.normal(0, 0.02 * DEG, (n, 3, 3)),  # some cases warn
        quantize_readings=quantize,
    )
    readings = tmp_path / "readings.npz"
    np.savez(
        readings,
        csm=r.csm_gimbals,
        lm=r.lm_gimbals,
        rc=random_rotations(rng, (n,)),
        rd=random_rotations(rng, (n,)),
    )
    outs = []
    for code in (ROOT, old):
        out = tmp_path / f"out-{len(outs)}.npz"
        run(code, "-c", SOLVE, str(code), str(readings), str(out))
        outs.append(dict(np.load(out)))
    new_out, old_out = outs
    assert set(new_out) == set(old_out)
    assert new_out["1_warning_flags"].any()  # the warnings are compared too, not only zeros
    for key in new_out:
        np.testing.assert_array_equal(new_out[key], old_out[key], err_msg=key)
    if quantize:  # and these were the table's
        assert solver.gimbals.count_sin_cos(np.moveaxis(r.csm_gimbals, -1, 0)) is not None
