"""A targeting correction model, from exact solves to a C function called through ctypes.

A targeting system does not solve an NLP at fire time: it carries a function
from what it knows before entry (here the misalignment θ_0 and its plane ψ_0)
to the entry correction and the aim-point offset. This script

* solves the exact compensation (:func:`rvcomp.targeting.compensate`'s NLP) on
  a grid of θ_0 and ψ_0 (:func:`rvcomp.targeting.correction_table`), and
  writes it as netCDF;
* fits the correction model, a CasADi Function
  (:func:`rvcomp.targeting.correction_model`);
* validates it at random points of the domain by re-simulating the corrected
  misaligned entry (:func:`rvcomp.targeting.validate_correction_model`);
* exports it as C (:func:`rvcomp.targeting.write_correction_c_code`), compiles
  it with the system's C compiler into a shared library, and calls
  ``rvcomp_correction`` through ctypes beside the CasADi model.

Run::

    python examples/correction_table.py            # 5 x 13 grid (65 solves), 200 checks
    python examples/correction_table.py --fast     # 4 x 9 grid (36 solves), 50 checks
    python examples/correction_table.py my_case.toml --out-dir build/
"""

from __future__ import annotations

import argparse
import ctypes
import math
import pathlib
import shutil
import subprocess
import sys

import numpy as np

import rvcomp
from rvcomp import targeting

GRID = ["entry.angle_of_attack=0:20 deg:5", "entry.misalignment_orientation=0:360 deg:13"]
GRID_FAST = ["entry.angle_of_attack=0:20 deg:4", "entry.misalignment_orientation=0:360 deg:9"]


def compile_library(source: pathlib.Path) -> ctypes.CDLL:
    """Compile the generated C into a shared library and load it."""
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        sys.exit("no C compiler (cc or gcc) found")
    library = source.with_name(f"lib{source.stem}.so")
    subprocess.run([compiler, "-shared", "-fPIC", "-O2", "-std=c99", "-o", str(library),
                    str(source), "-lm"], check=True)
    lib = ctypes.CDLL(str(library.resolve()))
    lib.rvcomp_correction.restype = ctypes.c_int
    lib.rvcomp_correction.argtypes = [ctypes.POINTER(ctypes.c_double)] * 2
    return lib


def call_c(lib, point, outputs: int):
    """``rvcomp_correction(in, out)``: its status and ``out``."""
    inputs = np.ascontiguousarray(point, dtype=float)
    out = np.zeros(outputs)
    status = lib.rvcomp_correction(inputs.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                                   out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    return status, out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", nargs="?", help="case file (default: the paper's case)")
    parser.add_argument("--fast", action="store_true", help="a coarser grid, fewer checks")
    parser.add_argument("--out-dir", default=".", help="folder of the files written")
    args = parser.parse_args(argv)
    case = rvcomp.load_case(args.case) if args.case else rvcomp.paper_case()
    folder = pathlib.Path(args.out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    grid, samples = (GRID_FAST, 50) if args.fast else (GRID, 200)

    table = targeting.correction_table(case, grid, out=folder / "corrections.nc")
    solved = int((table["solver_status"].values == targeting.STATUS_SOLVED).sum())
    print(f"table: {table['solver_status'].size} grid points, {solved} solved in "
          f"{table.attrs['wall_s']:.1f} s -> {folder / 'corrections.nc'}")

    model = targeting.correction_model(table)
    check = targeting.validate_correction_model(case, model, table, samples=samples, seed=1)
    print(f"model: harmonic, degree {targeting.harmonic_degree(table)}")
    print(f"validation at {check.samples} random points: max residual "
          f"{check.max_residual_m:.3g} m, RMS {check.rms_residual_m:.3g} m, p95 "
          f"{check.p95_residual_m:.3g} m, max fraction of the uncompensated miss "
          f"{check.max_fraction_of_uncompensated:.3g}")
    print(f"goal (under 1 % of the uncompensated miss): "
          f"{'met' if check.max_fraction_of_uncompensated < 0.01 else 'NOT met'}")

    source, header = targeting.write_correction_c_code(model, folder / "corrections.c",
                                                       targeting.grid_domain(table), check)
    lib = compile_library(source)
    point = np.array([math.radians(12.5), math.radians(200.0)])
    status, out = call_c(lib, point, model.n_out())
    expected = np.array([float(v) for v in model(*point)])
    print(f"C ({source}, {header}): rvcomp_correction(theta0 = 12.5 deg, plane = 200 deg) "
          f"returned {status}")
    for name, c_value, py_value in zip(model.name_out(), out, expected, strict=True):
        print(f"  {name:<26} C {c_value:+.15e}   CasADi {py_value:+.15e}")
    relative = np.max(np.abs(out - expected) / np.abs(expected))
    print(f"largest relative difference C - CasADi: {relative:.3g}")
    outside, _ = call_c(lib, [math.radians(25.0), 0.0], model.n_out())
    print(f"outside the domain (theta0 = 25 deg): returned {outside}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
