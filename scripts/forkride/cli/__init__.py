"""Command line for test engineers: forkride fit, check (a supplier or truck folder), ride and evaluate.

One module per command (:mod:`forkride.cli.fit`, :mod:`~forkride.cli.check`, :mod:`~forkride.cli.ride`,
:mod:`~forkride.cli.evaluate`); what they share is in :mod:`forkride.cli.common`. Same readers and the
same code as the pipeline. Exit status: 0 pass, 3 flagged (fit) or warnings only (check), 2 refused
input; bad input prints one line per problem (file: field: reason) on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import sys

from forkride import __version__
from forkride.cli.check import run_check
from forkride.cli.common import EXIT_REFUSED, UNITS, error
from forkride.cli.evaluate import run_evaluate
from forkride.cli.fit import run_fit
from forkride.cli.ride import run_ride
from forkride.errors import InputError

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="forkride", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"forkride {__version__}",
                   help="print the version and exit")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def reading(q):
        q.add_argument("--fs", type=float, default=None, metavar="HZ",
                       help="sample rate, Hz, for files with neither a time column nor a rate in the header; "
                            "refused if the file states a different one")
        q.add_argument("--units", default=None, choices=UNITS,
                       help="acceleration unit if the header does not say; refused if it says another")
        q.add_argument("--channel", default=None, metavar="C",
                       help="channel to read from a file holding several: its name as written in the file "
                            "or its 1-based number")

    fit = sub.add_parser("fit", help="identify tire stiffness k and damping c from drop-test exports",
                         description="Identify tire stiffness k and damping c from one or more repeat drops "
                                     "of one tire, check them against the protocol and print a verdict.")
    fit.add_argument("files", nargs="+", metavar="FILE", help="drop-test export(s) of repeat drops of one tire")
    fit.add_argument("--mass", type=float, required=True, metavar="KG", help="dropped mass incl. wheel, kg")
    fit.add_argument("--drop-height", type=float, required=True, metavar="M",
                     help="drop height, lowest point of tire to ground, m")
    reading(fit)
    fit.add_argument("--position", choices=["front", "rear"], default=None,
                     help="axle position, for the mass check against the reference wheel (default: the "
                          "position whose reference wheel mass is nearest --mass)")
    fit.add_argument("--config", default=None, metavar="FILE",
                     help="study configuration with the protocol checks (default: config.yaml here, else "
                          "the project's)")
    fit.add_argument("--plot", default=None, metavar="FILE",
                     help="write the measured versus simulated bounce of the first drop (.svg or .png)")
    fit.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")

    chk = sub.add_parser("check", help="validate a supplier or truck folder and read every export without fitting",
                         description="Validate raw_data/<supplier>/supplier.yaml, or a truck folder's truck.yaml "
                                     "(docs/truck.md), against its schema and read every export it names; print "
                                     "one row per file.")
    chk.add_argument("folder", metavar="FOLDER", help="the supplier folder, e.g. raw_data/acme, or a truck folder "
                                                      "(one holding truck.yaml), e.g. truck")
    chk.add_argument("--schema", default=None, metavar="FILE",
                     help="supplier schema (default: the project's workflow/schemas/supplier.schema.yaml; for a "
                          "truck folder truck.schema.yaml)")
    chk.add_argument("--config", default=None, metavar="FILE",
                     help="study configuration for the protocol warnings, or a truck folder's load cases and "
                          "raw_data suppliers (default: config.yaml here, else the project's)")
    chk.add_argument("--max-file-mb", type=float, default=64.0, metavar="MB",
                     help="largest export accepted, MiB (default 64)")
    chk.add_argument("--json", action="store_true", help="print the table as JSON")

    ride = sub.add_parser("ride", help="one measured ride of a truck folder: its true speed, its seat a_w and its seat",
                          description="Read one ride of a truck folder (docs/truck.md) and show what it gives by "
                                      "itself: the true speed and the first touch from the bar hits, the seat-base and "
                                      "seat-pad a_w over the track, and the seat fitted to its transmissibility.")
    ride.add_argument("folder", metavar="FOLDER", help="the truck folder (holding truck.yaml), e.g. truck")
    ride.add_argument("file", metavar="FILE", help="the ride's file as truck.yaml names it")
    ride.add_argument("--config", default=None, metavar="FILE",
                      help="study configuration: load cases and the track (default: config.yaml here, else the project's)")
    ride.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")

    ev = sub.add_parser("evaluate", help="ISO 2631-1 metrics of a measured acceleration record, tri-axial included",
                        description="ISO 2631-1 metrics of measured seat acceleration: one axis, or x, y and z "
                                    "(three files, three channels of one file, or a file whose channels are "
                                    "named for x, y and z), and the EU 2002/44/EC daily exposure of a day of "
                                    "tasks.")
    ev.add_argument("files", nargs="*", metavar="FILE",
                    help="one export (one axis, or three channels x, y, z) or three exports in the order x, y, z")
    reading(ev)
    ev.add_argument("--axes", default=None, metavar="X,Y,Z",
                    help="the channels of one file holding the x, y and z axes (names or 1-based numbers)")
    ev.add_argument("--weighting", default="Wk", choices=["Wk", "Wd"],
                    help="frequency weighting of a single-axis record: Wk vertical (default), Wd horizontal")
    ev.add_argument("--exposure-hours", type=float, default=8.0, metavar="H",
                    help="daily exposure time of the FILE(s), hours (default 8)")
    ev.add_argument("--task", action="append", default=[], metavar="FILE:HOURS",
                    help="a further task of the day: export and its daily hours; repeat for each task "
                         "(three files of one task: X.csv+Y.csv+Z.csv:HOURS)")
    ev.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    run = {"fit": run_fit, "check": run_check, "ride": run_ride, "evaluate": run_evaluate}[args.command]
    try:
        status, text = run(args)
    except InputError as exc:
        error(exc)
        return EXIT_REFUSED
    except OSError as exc:
        error(f"{exc.filename or ''}: file: {exc.strerror or exc}")
        return EXIT_REFUSED
    except Exception as exc:  # noqa: BLE001 - a test engineer gets one line, never a traceback
        error(f"{' '.join(getattr(args, 'files', []) or [getattr(args, 'folder', '')])}: analysis: "
              f"could not be analysed ({type(exc).__name__}: {exc})")
        return EXIT_REFUSED
    if text:
        sys.stdout.write(text)
    return status
