"""Generate rvcomp's shipped US 1976 Standard Atmosphere density table.

rvcomp does not depend on ussa1976 at run time (it brings xarray, scipy and
netCDF4); it ships the density this script computes with it, and
``tests/test_atmosphere.py`` checks that the shipped table still matches the
library. Run from the repository root::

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

OUT = pathlib.Path(__file__).resolve().parents[1] / "rvcomp" / "data" / "us76_density.csv"


def main() -> None:
    altitude = np.arange(0.0, ALTITUDE_TOP_M + ALTITUDE_STEP_M / 2, ALTITUDE_STEP_M)
    density = ussa1976.compute(z=altitude, variables=["rho"])["rho"].values
    header = (
        f"U.S. Standard Atmosphere 1976 density, computed with ussa1976 {ussa1976.__version__}"
        " by tools/generate_us76_table.py\naltitude_m,density_kg_m3"
    )
    np.savetxt(OUT, np.column_stack([altitude, density]), delimiter=",",
               fmt=["%.1f", "%.10e"], header=header, comments="# ")
    print(f"wrote {OUT} ({altitude.size} rows)")


if __name__ == "__main__":
    main()
