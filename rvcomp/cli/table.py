"""``rvcomp table``: a targeting correction table, its validated model, and the model as C."""

from __future__ import annotations

import pathlib
import time

from ..errors import CaseError
from ..io import check_output_path, require_tables
from ._common import (
    HelpFormatter,
    add_case_argument,
    add_force_argument,
    add_units_argument,
    case_from_args,
    check_outputs,
    connect_scheduler,
    emit_json,
    report_written,
    save_plot,
    units_from_args,
)

__all__ = ["EXAMPLES", "register", "run"]

EXAMPLES = """\
examples:
  rvcomp table --grid "angle_of_attack=0:20 deg:5" --grid "misalignment_orientation=0:360 deg:13" \\
               --out corrections.nc
  rvcomp table --grid "angle_of_attack=0:20 deg:5" --grid "misalignment_orientation=0:360 deg:13" \\
               --out corrections.nc --c-code corrections.c --validate 200 --plot residual.png
  rvcomp table my_case.toml --grid "angle_of_attack=0:10 deg:4" \\
               --grid "misalignment_orientation=0:360 deg:9" --grid "roll_rate=1:3 rev/s:3" \\
               --out table.nc --json
  rvcomp table --grid "angle_of_attack=0:20 deg:5" --grid "misalignment_orientation=0:360 deg:13" \
               --out corrections.nc --scheduler tcp://host:8786   # on a Dask cluster

Each --grid is NAME=START:STOP:N (N >= 2, START < STOP, units on both or only on STOP);
NAME is any case field a sweep accepts. The model's inputs, and the C function's in[],
are the --grid fields in the order given, in SI. A rerun with the same inputs continues
a table left unfinished in --out.
"""


def register(subparsers) -> None:
    """Add the ``table`` sub-command to the ``rvcomp`` parser.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    parser = subparsers.add_parser(
        "table", help="solve the compensation over a grid, fit and validate a correction "
                      "model, export it as C",
        description=(
            "Solve the exact compensation (the NLP of 'rvcomp compensate') at every point of a "
            "grid of case fields, warm-started along the grid, and write the corrections, aim "
            "offsets, uncompensated and residual misses as netCDF. Fit a smooth correction "
            "model (a CasADi Function) to the table, validate it by re-simulation at random "
            "points of the domain, and optionally write it as self-contained C."),
        epilog=EXAMPLES, formatter_class=HelpFormatter)
    add_case_argument(parser)
    parser.add_argument("--grid", action="append", required=True, metavar="NAME=START:STOP:N",
                        help="a grid axis; repeat for each field, in the model's input order")
    parser.add_argument("--out", required=True, metavar="FILE.nc",
                        help="the table (netCDF-4; written after every 10 points, so that a rerun "
                             "continues it)")
    parser.add_argument("--workers", type=int, default=1, metavar="W",
                        help="local worker processes, each solving a chunk of neighbouring "
                             "points")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="solve the chunks on this Dask scheduler instead, e.g. "
                             "tcp://host:8786 (pip install 'rvcomp[dask]')")
    parser.add_argument("--c-code", metavar="FILE.c",
                        help="write the model as C: FILE.c and FILE.h beside it")
    parser.add_argument("--validate", type=int, default=200, metavar="N",
                        help="random points of the domain where the model's residual miss is "
                             "measured by re-simulation (0: none)")
    parser.add_argument("--seed", type=int, default=1, metavar="S",
                        help="seed of the validation points")
    parser.add_argument("--method", choices=("harmonic", "bspline"), default="harmonic",
                        help="the model: least squares in (theta0 cos psi0, theta0 sin psi0) "
                             "polynomials, or CasADi's bspline through the grid")
    parser.add_argument("--degree", type=int, metavar="D",
                        help="degree of the harmonic model (default: the highest up to 5 the "
                             "grid determines)")
    parser.add_argument("--plot", metavar="FILE",
                        help="draw the validation residual over the domain (.png, .pdf, .svg, "
                             "...: the extension's format)")
    add_units_argument(parser)
    add_force_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    parser.set_defaults(func=run)


def _check_options(args) -> None:
    require_tables("--out", args.out)
    check_outputs(args, out="netcdf", plot="figure")
    if args.c_code:
        if pathlib.Path(args.c_code).suffix.lower() != ".c":
            raise CaseError("--c-code", args.c_code, "must end in .c (the header is written "
                            "beside it, as .h)")
        check_outputs(args, c_code="c")
        check_output_path("--c-code", pathlib.Path(args.c_code).with_suffix(".h"), "c",
                          force=args.force, command=args.command)
        if not pathlib.Path(args.c_code).stem.isidentifier():
            raise CaseError("--c-code", args.c_code, "the file's name (without .c) must be a C "
                            "identifier: letters, digits and underscores")
    if not 0 <= args.validate <= 100_000:
        raise CaseError("--validate", args.validate, "must be a number of points from 0 to "
                        "100000")
    if not 1 <= args.workers <= 256:
        raise CaseError("--workers", args.workers, "must be a number of processes from 1 to 256")
    if args.degree is not None and not 1 <= args.degree <= 8:
        raise CaseError("--degree", args.degree, "must be from 1 to 8")
    if args.plot and args.validate == 0:
        raise CaseError("--plot", args.plot, "draws the validation: give --validate N > 0")


def run(args) -> int:
    """Run ``rvcomp table``: solve the grid, fit, validate, export; print the summary or JSON.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        Exit status 0 (errors raise :class:`~rvcomp.errors.CaseError`, exit 2,
        or :class:`~rvcomp.errors.SolverError`, exit 1).
    """
    started = time.perf_counter()
    _check_options(args)
    # Imported here, not at module level: building the command line imports every command.
    from ..io import record_output
    from ..targeting import (
        correction_model,
        correction_table,
        failed_points,
        grid_domain,
        harmonic_degree,
        model_outputs,
        parse_grid_axis,
        validate_correction_model,
        write_correction_c_code,
    )

    axes = [parse_grid_axis(text) for text in args.grid]
    case = case_from_args(args)
    client = connect_scheduler(args.scheduler) if args.scheduler else None
    try:
        dataset = correction_table(case, axes, out=args.out, force=args.force,
                                   workers=args.workers, client=client,
                                   on_write=lambda path: record_output(path, args.command))
    finally:
        if client is not None:
            client.close()
    degree = (harmonic_degree(dataset) if args.degree is None else args.degree) \
        if args.method == "harmonic" else None
    model = correction_model(dataset, args.method, degree)
    validation = None
    if args.validate:
        validation = validate_correction_model(case, model, dataset, samples=args.validate,
                                               seed=args.seed)
    if args.c_code:
        source, header = write_correction_c_code(model, args.c_code, grid_domain(dataset),
                                                 validation)
        record_output(source, args.command)
        record_output(header, args.command)
    if args.plot:
        import numpy as np

        from ..plotting.correction import plot_correction_validation

        mesh = np.meshgrid(*[dataset[a.field].values for a in axes], indexing="ij")
        grid_points = np.column_stack([m.ravel() for m in mesh])
        save_plot(args, plot_correction_validation(validation, grid_points,
                                                   f"{case.name}: correction model",
                                                   units=units_from_args(args, case)))
    solved = int((dataset["solver_status"].values == 0).sum())
    data = {
        "case": case.name, "earth": dataset.attrs["earth_model"],
        "grid": [a.spec for a in axes], "fields": [a.field for a in axes],
        "points": int(dataset["solver_status"].size), "solved": solved,
        "failed": failed_points(dataset),
        "table_wall_s": float(dataset.attrs["wall_s"]),
        "model": {"method": args.method, "degree": degree,
                  "outputs": model_outputs(dataset)},
        "validation": None if validation is None else validation.to_dict(),
        "files": {"table": args.out, "c_code": args.c_code,
                  "header": (str(pathlib.Path(args.c_code).with_suffix(".h"))
                             if args.c_code else None), "plot": args.plot},
        "wall_s": time.perf_counter() - started,
    }
    if args.json:
        emit_json(data)
    else:
        from ..reports.tables import correction_table_report

        print(correction_table_report(data, units_from_args(args, case)))
        report_written(("table", args.out), ("C code", args.c_code),
                       ("C header", data["files"]["header"]), ("figure", args.plot))
    return 0
