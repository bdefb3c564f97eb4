#!/usr/bin/env python3
"""Reference roots for the stability core (firmware-core::stability), made with numpy.roots
(companion-matrix eigenvalues, LAPACK).

Inputs:
  * testdata/thesis/stability_modes.csv: the thesis's characteristic polynomials (Saputra 2011,
    Tables 6.44, 6.47, 6.48, 6.51), column `denominator`;
  * textbook Routh cases: N. S. Nise, Control Systems Engineering, Example 6.2
    (s^5+2s^4+3s^3+6s^2+5s+3, zero first element) and Example 6.4 (s^5+7s^4+6s^3+42s^2+8s+56,
    zero row); (s^2+1)^2(s+1) (repeated jw pair); s^4 - 1; s^4+s^3+2s^2+2s+3.

Output: testdata/reference/stability/roots.csv, one row per root:
  source,polynomial,root_re,root_im,omega_n_radps,zeta
(omega_n and zeta for roots with positive imaginary part only). Run from the repository root:
  python3 scripts/reference/stability_reference.py
"""
import csv
import re
import sys

import numpy as np

def parse(text):
    """Descending coefficients of a polynomial in s written like the thesis tables."""
    coeffs = {}
    s = text.replace(" ", "")
    for m in re.finditer(r"([+-]?)([0-9.]*(?:[eE][+-]?\d+)?)(s(?:\^(\d+))?)?", s):
        if m.group(0) == "":
            continue
        sign = -1.0 if m.group(1) == "-" else 1.0
        num = m.group(2)
        power = 0
        if m.group(3):
            power = int(m.group(4)) if m.group(4) else 1
        coef = float(num) if num else 1.0
        coeffs[power] = coeffs.get(power, 0.0) + sign * coef
    deg = max(coeffs)
    return [coeffs.get(p, 0.0) for p in range(deg, -1, -1)]


def main():
    rows = []
    with open("testdata/thesis/stability_modes.csv", newline="") as f:
        for r in csv.DictReader(f):
            src = f"thesis table {r['table']} {r['mode']} {r['sweep']}={r['value']}"
            rows.append((src, r["denominator"]))
    rows += [
        ("Nise Example 6.2", "s^5 + 2 s^4 + 3 s^3 + 6 s^2 + 5 s + 3"),
        ("Nise Example 6.4", "s^5 + 7 s^4 + 6 s^3 + 42 s^2 + 8 s + 56"),
        ("(s^2+1)^2 (s+1)", "s^5 + s^4 + 2 s^3 + 2 s^2 + s + 1"),
        ("(s-1)(s+1)(s^2+1)", "s^4 - 1"),
        ("epsilon exercise", "s^4 + s^3 + 2 s^2 + 2 s + 3"),
    ]
    out = csv.writer(sys.stdout if len(sys.argv) > 1 and sys.argv[1] == "-" else
                     open("testdata/reference/stability/roots.csv", "w", newline=""),
                     lineterminator="\n")
    out.writerow(["source", "polynomial", "root_re", "root_im", "omega_n_radps", "zeta"])
    for src, poly in rows:
        roots = np.roots(parse(poly))
        roots = sorted(roots, key=lambda z: (round(z.real, 12), -z.imag))
        for z in roots:
            wn = zeta = ""
            if z.imag > 1e-9:
                wn = repr(float(abs(z)))
                zeta = repr(float(-z.real / abs(z)))
            out.writerow([src, poly, repr(float(z.real)), repr(float(z.imag)), wn, zeta])


if __name__ == "__main__":
    main()
