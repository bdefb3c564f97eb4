#!/usr/bin/env python3
"""Reference skin-friction coefficients for firmware-core/src/hydro/friction.rs.

Formulas (equations.md section 2):
  * ITTC 1957 model-ship correlation line (8th ITTC, Madrid 1957; ITTC Recommended
    Procedure 7.5-02-02-02):  C_f = 0.075 / (log10(Re) - 2)**2
  * Schoenherr (1932), Trans. SNAME 40, mean line:  0.242 / sqrt(C_f) = log10(Re * C_f)
    solved here by plain bisection on C_f in [1e-5, 0.1] to 1e-15 relative (independent of
    the Newton iteration used in the Rust code).

Run: python3 scripts/reference/friction_reference.py   (standard library only)
"""
import math


def ittc1957(re):
    return 0.075 / (math.log10(re) - 2.0) ** 2


def schoenherr(re):
    lo, hi = 1e-5, 0.1

    def h(cf):
        return 0.242 / math.sqrt(cf) - math.log10(re * cf)

    # h decreases with cf: h(lo) > 0 > h(hi)
    while hi - lo > 1e-15 * hi:
        mid = 0.5 * (lo + hi)
        if h(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


if __name__ == "__main__":
    print("re,cf_ittc1957,cf_schoenherr")
    for re in (1e5, 1e6, 5e6, 1e7, 1e8, 1e9):
        print(f"{re:.1e},{ittc1957(re):.16e},{schoenherr(re):.16e}")
