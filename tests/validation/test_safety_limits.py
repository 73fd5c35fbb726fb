"""Safety limit formulas against the evaluated tables of REFERENCES 2.3 [D].

Nadal: Y/Q = (tan g - mu) / (1 + mu tan g). Prud'homme: (sum Y)lim = alpha (10 + P0/3) kN
(thesis Eq. 6-7). The tables are printed to 4 significant digits after the point (Nadal) and to
0.01 kN (Prud'homme); every tabulated entry is within 1e-4 relative of the exact value (largest:
36.83 for 36.8333, 9e-5), so relative 1e-4 is the rounding of the tables.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bogie_cli.errors import InputError
from bogie_cli.post.safety import (
    nadal_limit,
    prudhomme_limit,
    simplified_stability_limits,
    static_axle_load,
)

DEG = np.pi / 180.0

# tests/data/post/nadal_prudhomme.csv: copied from REFERENCES.md 2.3 (see tests/data/README.md).
_ROWS = [line.split(",") for line in
         (Path(__file__).resolve().parents[1] / "data" / "post" / "nadal_prudhomme.csv")
         .read_text().splitlines() if line and not line.startswith(("#", "kind"))]
NADAL = [(float(a), float(b), float(v)) for kind, a, b, v in _ROWS if kind == "nadal"]
PRUDHOMME = [(float(a), float(b), float(v)) for kind, a, b, v in _ROWS if kind == "prudhomme"]


@pytest.mark.parametrize(("angle", "mu", "expected"), NADAL)
def test_nadal_table(angle, mu, expected):
    # REFERENCES 2.3 [D], 4 decimals -> relative 1e-4.
    assert float(nadal_limit(angle * DEG, mu)) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize(("p0_kn", "alpha", "expected_kn"), PRUDHOMME)
def test_prudhomme_table(p0_kn, alpha, expected_kn):
    # REFERENCES 2.3 [D] (alpha = 0.85 for freight is [U] as a rule, but the arithmetic is
    # what is checked); SI inside: P0 in N, limit in N; 2-decimal kN table -> relative 1e-4.
    assert float(prudhomme_limit(p0_kn * 1e3, alpha=alpha)) == pytest.approx(expected_kn * 1e3,
                                                                              rel=1e-4)


def test_tables_are_complete():
    assert len(NADAL) == 5 and len(PRUDHOMME) == 8


def test_static_axle_load_thesis_eq7():
    # Thesis Eq. 7: 2 Q0 = m g / n. A 64 t car on 4 axles with g = 9.81: 156.96 kN (exact).
    assert static_axle_load(64000.0, 4) == pytest.approx(156960.0, rel=1e-12)
    with pytest.raises(InputError):
        static_axle_load(-1.0, 4)


def test_simplified_method_limits():
    # REFERENCES 7 [U] (memory of EN 14363): rms limit (12 - m+/5)/2, peak 12 - m+/5, m+ in t.
    # Only the arithmetic is checked here, not the standard: a 2.5 t bogie -> 5.75 and 11.5.
    rms_limit, peak_limit = simplified_stability_limits(2500.0)
    assert rms_limit == pytest.approx(5.75, rel=1e-12)
    assert peak_limit == pytest.approx(11.5, rel=1e-12)
