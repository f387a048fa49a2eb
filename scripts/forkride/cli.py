"""Command line for single files: ``forkride fit`` and ``forkride evaluate``.

Test engineers check one export before a full run; the pipeline calls the same functions.
Bad input prints one line (file: field: reason) on stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys

from forkride.errors import InputError
from forkride.pipeline.jsonio import dumps


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="forkride", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    fit = sub.add_parser("fit", help="identify tire stiffness k and damping c from one drop-test export")
    fit.add_argument("file")
    fit.add_argument("--mass", type=float, required=True, metavar="KG", help="dropped mass incl. wheel, kg")
    fit.add_argument("--drop-height", type=float, required=True, metavar="M",
                     help="drop height, lowest point of tire to ground, m")
    fit.add_argument("--fs", type=float, default=None, metavar="HZ",
                     help="sample rate if the file has neither a time column nor a rate in its header")
    fit.add_argument("--units", default=None, choices=["m/s^2", "g", "mm/s^2"],
                     help="acceleration unit if the header does not say")
    fit.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")

    ev = sub.add_parser("evaluate", help="ISO 2631-1 metrics of a measured vertical acceleration record")
    ev.add_argument("file")
    ev.add_argument("--fs", type=float, default=None, metavar="HZ")
    ev.add_argument("--units", default=None, choices=["m/s^2", "g", "mm/s^2"])
    ev.add_argument("--weighting", default="Wk", choices=["Wk", "Wd"],
                    help="frequency weighting: Wk vertical (default), Wd horizontal")
    ev.add_argument("--exposure-hours", type=float, default=8.0, metavar="H",
                    help="daily exposure for A(8), hours (default 8)")
    ev.add_argument("--json", action="store_true")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from forkride.exports import readers

    try:
        record = readers.read(args.file, fs_hz=args.fs, units=args.units)
        if args.command == "fit":
            from forkride import identify

            result = identify.identify_record(record, mass_kg=args.mass, drop_height_m=args.drop_height)
            text = identify.format_text(result)
        else:
            from forkride.evaluate import iso2631

            result = iso2631.evaluate_record(record, weighting=args.weighting,
                                             exposure_hours=args.exposure_hours)
            text = iso2631.format_text(result)
    except InputError as exc:
        print(f"forkride: error: {exc}", file=sys.stderr)
        return 2
    sys.stdout.write(dumps(result) if args.json else text.rstrip("\n") + "\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
