"""``imu-solve``: the solvers from the command line, on JSON files in degrees.

Exit status: 0 solved; 1 the input was refused (unreadable file, bad JSON,
unknown key, bad value); 2 bad command line; 3 the geometry is degenerate (the
formulas are 0/0 there); 70 an internal error (a bug: please report it).
On any error one line goes to stderr and nothing to stdout.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

from . import __version__
from .accuracy import predicted_docked_error
from .eigen import docked_torquing_angles
from .errors import DegenerateGeometryError
from .jsonio import (
    docked_output,
    loads,
    lsq_output,
    plan_output,
    read_docked,
    read_plan,
    read_stars,
    read_transfer,
    stars_output,
    transfer_output,
)
from .least_squares import LeastSquaresSolution, docked_least_squares
from .planner import ManeuverPlan, PlanMode, plan_docked_maneuvers
from .stars import star_torquing_angles
from .transfer import transfer_lm_gimbals
from .units import ARCSEC, DEG

EXIT_INPUT = 1
EXIT_USAGE = 2
EXIT_DEGENERATE = 3
EXIT_INTERNAL = 70
PROG = "imu-solve"


class CliError(Exception):
    """An error to print as one line, with its exit status."""

    def __init__(self, message: str, status: int) -> None:
        super().__init__(message)
        self.status = status


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line instead of the usage text."""

    def error(self, message: str) -> NoReturn:
        raise CliError(f"{message} (see `{PROG} --help`)", EXIT_USAGE)


def _read(path: str) -> Any:
    try:
        if path == "-":
            text = sys.stdin.read()
        else:
            with open(path, encoding="utf-8") as f:
                text = f.read()
    except OSError as exc:
        raise CliError(f"cannot read {path}: {exc.strerror or exc}", EXIT_INPUT) from None
    except UnicodeDecodeError:
        raise CliError(f"cannot read {path}: it is not UTF-8 text", EXIT_INPUT) from None
    try:
        return loads(text)
    except json.JSONDecodeError as exc:
        name = "stdin" if path == "-" else path
        raise CliError(f"{name} is not valid JSON: {exc}", EXIT_INPUT) from None
    except ValueError as exc:
        raise CliError(f"{path}: {exc}", EXIT_INPUT) from None


def _signed(x: float) -> str:
    return f"{round(x, 5) + 0.0:+11.5f}"  # + 0.0 turns -0.0 into 0.0


def _warning_lines(warnings: Sequence[str]) -> list[str]:
    if not warnings:
        return ["  WARNINGS   NONE"]
    return ["  WARNINGS"] + [f"   - {w}" for w in warnings]


def _torquing_lines(t: dict[str, float]) -> list[str]:
    return [
        "  GYRO          TORQUING ANGLE (DEG)",
        f"  X   OT       {_signed(t['x'])}",
        f"  Y   IN       {_signed(t['y'])}",
        f"  Z   MI       {_signed(t['z'])}",
        "  TORQUE ORDER Y (IN), Z (MI), X (OT)",
    ]


def show_docked(out: dict[str, Any], mode: int, predicted_arcsec: float | None = None) -> str:
    """The RTCC-style display of a docked solution."""
    phi2 = "  ----  " if out["phi2_deg"] is None else f"{out['phi2_deg']:9.4f}"
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE {mode}",
        *_torquing_lines(out["torquing_deg"]),
        f"  PHI1 {out['phi1_deg']:9.4f}   PHI2 {phi2}   THETA {out['theta_deg']:9.4f}   (DEG)",
        *(
            [
                f"  PREDICTED 1-SIGMA PLATFORM ERROR {predicted_arcsec:7.1f} ARCSEC (CDU-QUANTIZED READINGS)"
            ]
            if predicted_arcsec is not None
            else []
        ),
        *_warning_lines(out["warnings"]),
    ]
    return "\n".join(lines)


def show_stars(out: dict[str, Any]) -> str:
    """The display of a two-star solution."""
    diff = round(out["star_angle_present_deg"] - out["star_angle_reference_deg"], 4) + 0.0
    lines = [
        "IMU FINE ALIGNMENT GYRO TORQUING ANGLES  TWO STARS",
        *_torquing_lines(out["torquing_deg"]),
        f"  STAR ANGLE  SIGHTED {out['star_angle_present_deg']:9.4f}   CATALOG "
        f"{out['star_angle_reference_deg']:9.4f}   DIFFERENCE {diff:+8.4f}   (DEG)",
        *_warning_lines(out["warnings"]),
    ]
    return "\n".join(lines)


def show_transfer(out: dict[str, Any]) -> str:
    """The display of a predicted set of LM gimbal angles."""
    i, m, o = out["lm_gimbals_deg"]
    return "\n".join(
        [
            "LM GIMBAL ANGLES  CONVENTIONAL DOCKED TRANSFER (NOMINAL DOCKING)",
            "  GIMBAL        ANGLE (DEG)",
            f"  IGA          {i:11.5f}",
            f"  MGA          {m:+11.5f}",
            f"  OGA          {o:11.5f}",
        ]
    )


def show_docked_lsq(out: dict[str, Any], sol: LeastSquaresSolution) -> str:
    """The RTCC-style display of a least-squares docked solution: each observation with its
    rotation angle and the weight it got."""
    phis = out["phi_deg"]
    weights = [float(w) for w in sol.weights]
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  LEAST SQUARES  "
        f"{len(phis) + 1} ATTITUDES",
        *_torquing_lines(out["torquing_deg"]),
        "  OBSERVATION          PHI (DEG)   WEIGHT",
        *(
            f"  EIGEN AXIS {j + 1}  {j + 1}-{j + 2}  {phi:9.4f}   {w:6.3f}"
            for j, (phi, w) in enumerate(zip(phis, weights, strict=False))
        ),
        *(
            f"  X AXIS  ATT {a}       {'----':>9s}   {w:6.3f}"
            for a, w in zip(sol.x_axis_attitudes, weights[len(phis) :], strict=True)
        ),
        f"  SPREAD THETA {float(sol.theta) / DEG:9.4f} (DEG)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {out['predicted_error_arcsec']:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        *_warning_lines(out["warnings"]),
    ]
    return "\n".join(lines)


def _docked_lsq(kwargs: dict[str, Any]) -> tuple[dict[str, Any], str]:
    sol = docked_least_squares(**kwargs)
    out = lsq_output(sol)
    return out, show_docked_lsq(out, sol)


def _docked(doc: Any) -> tuple[dict[str, Any], str]:
    kwargs = read_docked(doc)
    if kwargs["mode"] == "lsq":
        return _docked_lsq({key: v for key, v in kwargs.items() if key != "mode"})
    out = docked_output(docked_torquing_angles(**kwargs))
    predicted = predicted_docked_error(
        kwargs["csm_gimbals"],
        kwargs["lm_gimbals"],
        mode=kwargs["mode"],
        x_axis_attitude=kwargs.get("x_axis_attitude", 1),
        refsmmat_csm=kwargs.get("refsmmat_csm"),
        refsmmat_lm_desired=kwargs.get("refsmmat_lm_desired"),
    )
    return out, show_docked(out, kwargs["mode"], float(predicted.total) / ARCSEC)


def _stars(doc: Any) -> tuple[dict[str, Any], str]:
    out = stars_output(star_torquing_angles(**read_stars(doc)))
    return out, show_stars(out)


def _transfer(doc: Any) -> tuple[dict[str, Any], str]:
    out = transfer_output(transfer_lm_gimbals(**read_transfer(doc)))
    return out, show_transfer(out)


def show_plan(out: dict[str, Any], plan: ManeuverPlan) -> str:
    """The RTCC-style display of a maneuver plan: the attitudes to fly (CSM gimbal angles),
    the LM angles to expect there, and each maneuver's single-axis rotation."""
    method = "LEAST SQUARES" if plan.mode is PlanMode.LSQ else f"MODE {plan.mode.value}"
    k = len(out["csm_gimbals_deg"])
    lines = [
        f"DOCKED ALIGNMENT MANEUVER PLAN  EIGEN VECTOR METHOD  {method}  {k} ATTITUDES",
        "  ATT   CSM IGA   CSM MGA   CSM OGA     LM IGA    LM MGA    LM OGA   (DEG)",
    ]
    for j, (c, m) in enumerate(zip(out["csm_gimbals_deg"], out["lm_gimbals_deg"], strict=True)):
        lines.append(
            f"  {j + 1:3d}  {c[0]:8.2f}  {c[1]:+8.2f}  {c[2]:8.2f}   {m[0]:8.2f}  {m[1]:+8.2f}  "
            f"{m[2]:8.2f}"
        )
    lines.append("  MANEUVER   ROTATION (DEG)   AXIS IN CSM PLATFORM (X, Y, Z)")
    for j, (phi, axis) in enumerate(zip(out["phi_deg"], plan.axes, strict=True)):
        x, y, z = (round(float(a), 4) + 0.0 for a in axis)
        lines.append(f"  {j + 1} TO {j + 2}     {phi:9.2f}        {x:+7.4f} {y:+7.4f} {z:+7.4f}")
    theta_note = {
        PlanMode.MODE_1: "BETWEEN THE EIGEN AXES",
        PlanMode.MODE_2: "ROTATION AXIS TO DOCKED X AXIS",
        PlanMode.LSQ: "SPREAD OF THE AXES",
    }[plan.mode]
    lines += [
        f"  THETA {out['theta_deg']:7.2f} (DEG, {theta_note})",
        f"  MAX |MGA| ALONG THE MANEUVERS {out['max_mga_deg']:6.2f} (DEG, LIMIT "
        f"{plan.max_mga_limit / DEG:.2f}, BOTH IMUS)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {out['predicted_error_arcsec']:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        "  MANEUVER EACH STEP ABOUT ONE AXIS; READ BOTH IMUS AT EVERY ATTITUDE, 1 FIRST"
        + ("; X AXIS AT ATT 1" if plan.mode is PlanMode.MODE_2 else ""),
    ]
    return "\n".join(lines)


def _plan(doc: Any) -> tuple[dict[str, Any], str]:
    plan = plan_docked_maneuvers(**read_plan(doc))
    out = plan_output(plan)
    return out, show_plan(out, plan)


COMMANDS: dict[str, tuple[Callable[[Any], tuple[dict[str, Any], str]], str]] = {
    "docked": (
        _docked,
        "LM torquing angles from docked CSM and LM readings (1969 eigen vector method)",
    ),
    "stars": (_stars, "torquing angles from two star sightings (1972 Shuttle fine alignment)"),
    "transfer": (_transfer, "LM gimbal angles predicted from CSM gimbal angles (nominal docking)"),
    "plan": (
        _plan,
        "the docked attitudes to fly for the smallest predicted error, |MGA| within a limit",
    ),
}


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=PROG,
        description="IMU platform alignment of the Apollo and Shuttle era. Input and output "
        "JSON are in degrees; see the README for the forms and assets/examples/ for samples.",
        epilog="exit status: 0 solved, 1 input refused, 2 bad command line, 3 degenerate geometry",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, (_, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument("file", metavar="FILE", help="JSON input file, or - for stdin")
        p.add_argument("--json", action="store_true", help="print the result as JSON")
    text = "Monte Carlo accuracy study: residual platform error over phi x theta (modes 1 and 2) and of the conventional transfer against misalignment, with the predicted error"
    acc = sub.add_parser("accuracy", help=text.split(":")[0], description=text)
    acc.add_argument(
        "--cases",
        type=_positive_int,
        default=50_000,
        help="Monte Carlo cases in all, spread over the cells (default 50000)",
    )
    acc.add_argument(
        "--noise",
        default="cdu",
        metavar="cdu|gauss:SIGMA_ARCSEC",
        help="reading noise: CDU quantization (default) or Gaussian with sigma in arcsec",
    )
    acc.add_argument("--plot", metavar="FILE.png", help="write heat maps of the table to FILE.png")
    acc.add_argument("--seed", type=int, default=1969, help="random seed (default 1969)")
    acc.add_argument("--json", action="store_true", help="print the table as JSON")
    return parser


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number of cases, got {text!r}"
        ) from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1 case, got {value}")
    return value


def _progress(done: int, total: int, what: str) -> None:
    """A one-line progress bar on stderr (only when stderr is a terminal)."""
    width = 30
    filled = width * done // total
    end = "\n" if done == total else ""
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {what:<45s}{end}")
    sys.stderr.flush()


def _accuracy(args: argparse.Namespace) -> str:
    from . import study

    try:
        noise = study.Noise.parse(args.noise)
    except ValueError as exc:
        raise CliError(f"--noise: {exc}", EXIT_USAGE) from None
    if args.plot is not None:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise CliError(
                "--plot needs matplotlib: `uv sync --extra plot` or `pip install matplotlib`",
                EXIT_USAGE,
            ) from None
    result = study.run(
        args.cases, noise, seed=args.seed, progress=_progress if sys.stderr.isatty() else None
    )
    if args.plot is not None:
        try:
            study.plot(result, args.plot)
        except OSError as exc:
            raise CliError(f"cannot write {args.plot}: {exc.strerror or exc}", EXIT_INPUT) from None
    return json.dumps(study.to_json(result), indent=2) if args.json else study.table(result)


def run(argv: Sequence[str] | None = None) -> str:
    """Parse ``argv``, solve, and return the text to print; raises CliError."""
    args = build_parser().parse_args(argv)
    if args.command == "accuracy":
        return _accuracy(args)
    doc = _read(args.file)
    solve = COMMANDS[args.command][0]
    try:
        out, text = solve(doc)
    except DegenerateGeometryError as exc:
        raise CliError(f"degenerate geometry: {exc}", EXIT_DEGENERATE) from None
    except ValueError as exc:
        raise CliError(str(exc), EXIT_INPUT) from None
    return json.dumps(out, indent=2) if args.json else text


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point; returns the exit status."""
    try:
        text = run(argv)
    except CliError as exc:
        print(f"{PROG}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return exc.status
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug of ours: still one line, never a traceback
        print(f"{PROG}: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return EXIT_INTERNAL
    try:
        print(text)
        sys.stdout.flush()
    except BrokenPipeError:
        sys.stderr.close()  # the reader went away; say nothing more
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
