"""The correction model as C: compiled by the system compiler, called through ctypes."""

import ctypes
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest

import rvcomp
from rvcomp import targeting
from rvcomp.errors import CaseError

GRID = ["angle_of_attack=0:20 deg:3", "misalignment_orientation=0:360 deg:7"]
COMPILER = shutil.which("cc") or shutil.which("gcc")
needs_compiler = pytest.mark.skipif(COMPILER is None, reason="no C compiler on this machine")


@pytest.fixture(scope="module")
def case():
    return rvcomp.paper_case()


@pytest.fixture(scope="module")
def table(case):
    """21 exact solves (about 3 s): the C must equal the model, however good the model is."""
    return targeting.correction_table(case, GRID)


@pytest.fixture(scope="module")
def validation(case, table):
    return targeting.validate_correction_model(case, targeting.correction_model(table), table,
                                               samples=20, seed=5)


def _compile(source: pathlib.Path, standard: str = "c99") -> ctypes.CDLL:
    library = source.with_name(f"lib{source.stem}_{standard}.so")
    subprocess.run([COMPILER, "-shared", "-fPIC", "-O2", f"-std={standard}", "-pedantic",
                    "-Wall", "-Werror", "-Wno-unused-parameter", "-o", str(library),
                    str(source), "-lm"], check=True, capture_output=True, text=True)
    lib = ctypes.CDLL(str(library))
    lib.rvcomp_correction.restype = ctypes.c_int
    lib.rvcomp_correction.argtypes = [ctypes.POINTER(ctypes.c_double)] * 2
    return lib


def _call(lib, point, outputs: int):
    inputs = np.ascontiguousarray(point, dtype=float)
    out = np.full(outputs, np.nan)
    status = lib.rvcomp_correction(inputs.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                                   out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    return status, out


@needs_compiler
@pytest.mark.parametrize("method, standard", [("harmonic", "c89"), ("bspline", "c99")])
def test_compiled_c_equals_the_model(table, validation, tmp_path, method, standard):
    model = targeting.correction_model(table, method)
    source, header = targeting.write_correction_c_code(
        model, tmp_path / f"corr_{method}.c", targeting.grid_domain(table), validation)
    lib = _compile(source, standard)
    expected = np.vstack([np.asarray(v).ravel()
                          for v in model.map(validation.samples)(*validation.points.T)])
    for point, want in zip(validation.points, expected.T, strict=True):
        status, got = _call(lib, point, model.n_out())
        assert status == 0
        # Measured: bit-identical (same operations); 1e-12 as the issue asks.
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-300)
    # The domain's corners are inside.
    for corner in ([0.0, 0.0], [np.radians(20), 2 * np.pi]):
        assert _call(lib, corner, model.n_out())[0] == 0


@needs_compiler
def test_outside_the_domain_returns_the_input_index(table, validation, tmp_path):
    model = targeting.correction_model(table)
    source, _ = targeting.write_correction_c_code(model, tmp_path / "corr.c",
                                                  targeting.grid_domain(table), validation)
    lib = _compile(source)
    for point, status in (([np.radians(20.001), 1.0], 1), ([-1e-12, 1.0], 1),
                          ([0.1, 2 * np.pi + 1e-9], 2), ([0.1, np.nan], 2),
                          ([np.nan, 1.0], 1)):
        code, out = _call(lib, point, model.n_out())
        assert code == status
        assert np.isnan(out).all()  # untouched


def test_generated_code_allocates_nothing_and_the_header_documents_it(table, validation,
                                                                     tmp_path):
    model = targeting.correction_model(table, "bspline")  # the one with work vectors
    source, header = targeting.write_correction_c_code(model, tmp_path / "corr.c",
                                                       targeting.grid_domain(table), validation)
    code = source.read_text()
    assert not re.search(r"\b(malloc|calloc|realloc|free)\s*\(", code)
    assert "int rvcomp_correction(const double *in, double *out)" in code
    text = header.read_text()
    for needed in ("in[0]  entry.angle_of_attack  [rad]  in [0, 0.3490658503988659]",
                   "in[1]  entry.misalignment_orientation  [rad]",
                   "out[0] delta_flight_path_angle  [rad]", "out[1] delta_heading  [rad]",
                   "out[3] aim_offset_crossrange  [m]", "Validated error: at 20 random points",
                   f"at most {validation.max_residual_m:.3g} m",
                   "int rvcomp_correction(const double *in, double *out);"):
        assert needed in text


def test_a_c_file_name_must_be_a_c_identifier(table, tmp_path):
    model = targeting.correction_model(table)
    with pytest.raises(CaseError, match="--c-code"):
        targeting.write_correction_c_code(model, tmp_path / "my-table.c",
                                          targeting.grid_domain(table))
    with pytest.raises(CaseError, match="--c-code"):
        targeting.write_correction_c_code(model, tmp_path / "table.cpp",
                                          targeting.grid_domain(table))


@needs_compiler
@pytest.mark.slow
def test_the_correction_table_example(tmp_path):
    """examples/correction_table.py --fast: builds, validates, exports, compiles and calls C."""
    from tests.test_examples import NUMBER, run_example

    out = run_example("correction_table.py", "--fast", cwd=tmp_path, timeout=300)
    assert "table: 36 grid points, 36 solved" in out
    fraction = re.search(rf"max fraction of the uncompensated miss ({NUMBER})", out)
    # Measured with --fast (36 solves, degree 3): 0.00137.
    assert fraction and float(fraction.group(1)) < 0.01
    assert "goal (under 1 % of the uncompensated miss): met" in out
    assert "returned 0" in out
    difference = re.search(rf"largest relative difference C - CasADi: ({NUMBER})", out)
    # Measured 0 (the same operations in the same order); 1e-12 allows a compiler's FMA.
    assert difference and float(difference.group(1)) < 1e-12
    assert "outside the domain (theta0 = 25 deg): returned 1" in out
    for name in ("corrections.nc", "corrections.c", "corrections.h"):
        assert (tmp_path / name).is_file()
