"""examples/geodetic_targeting.py runs with --fast and prints what the docs say.

(tests/test_examples.py runs the other examples; this one has its own file, slow.)
"""

import re

import pytest

from tests.test_examples import NUMBER, run_example


@pytest.mark.slow
def test_geodetic_targeting(tmp_path):
    out = run_example("geodetic_targeting.py", "--fast", "--plot", "h.png", "--history",
                      "h.parquet", cwd=tmp_path, timeout=300)
    residual = re.search(rf"residual miss\s+({NUMBER}) ft", out)
    assert residual and float(residual.group(1)) * 0.3048 < 0.01
    assert "corrected impact      latitude +28.500000 deg, longitude -78.990000 deg" in out
    cep = {k: float(v) for k, v in re.findall(rf"CEP (\w+)\s+({NUMBER}) m", out)}
    # The known misalignment's compensation halves the CEP (12.0 to 6.0 m with 400
    # samples; 9.3 to 6.2 m with the 48 of --fast).
    assert cep["compensated"] < 0.8 * cep["uncompensated"]
    # The rotation table's row of docs/howto/rotating-earth.md (+0.599 m, Eötvös).
    row = next(line for line in out.splitlines() if re.match(r"\s+0\s+90\s+90 \|", line))
    assert float(row.split("|")[3].split()[0]) == pytest.approx(0.599, abs=0.002)
    assert (tmp_path / "h.png").stat().st_size > 20_000
    assert (tmp_path / "h.parquet").stat().st_size > 10_000
