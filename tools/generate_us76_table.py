"""Generate rvcomp's shipped US 1976 Standard Atmosphere tables: density and temperature.

rvcomp does not depend on ussa1976 at run time (it brings xarray, scipy and
netCDF4); it ships the density and temperature this script computes with it,
and the tests (``tests/test_atmosphere.py`` for the density,
``tests/case/test_temperature.py`` for the temperature) check that the
shipped tables still match the library. Run from the repository root::

    pip install ussa1976
    python tools/generate_us76_table.py
"""

from __future__ import annotations

import pathlib

import numpy as np
import ussa1976

#: Altitude grid [m]: 0 to 200 km every 100 m covers every ballistic entry
#: altitude of interest with a spline error far below the model's own.
ALTITUDE_STEP_M = 100.0
ALTITUDE_TOP_M = 200_000.0

DATA = pathlib.Path(__file__).resolve().parents[1] / "rvcomp" / "data"

#: (ussa1976 variable, file, column header, number format).
TABLES = (
    ("rho", "us76_density.csv", "density", "altitude_m,density_kg_m3", "%.10e"),
    ("t", "us76_temperature.csv", "temperature", "altitude_m,temperature_K", "%.8f"),
)


def main() -> None:
    altitude = np.arange(0.0, ALTITUDE_TOP_M + ALTITUDE_STEP_M / 2, ALTITUDE_STEP_M)
    computed = ussa1976.compute(z=altitude, variables=[t[0] for t in TABLES])
    for variable, name, what, columns, number in TABLES:
        header = (f"U.S. Standard Atmosphere 1976 {what}, computed with ussa1976 "
                  f"{ussa1976.__version__} by tools/generate_us76_table.py\n{columns}")
        out = DATA / name
        np.savetxt(out, np.column_stack([altitude, computed[variable].values]), delimiter=",",
                   fmt=["%.1f", number], header=header, comments="# ")
        print(f"wrote {out} ({altitude.size} rows)")


if __name__ == "__main__":
    main()
