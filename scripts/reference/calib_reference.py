#!/usr/bin/env python3
"""Reference values for the calib crate, computed with numpy / statsmodels / scipy.

Source data: testdata/thesis/calibration_rig_rpm_thrust.csv (Saputra 2011, thesis Table 6.38:
rig thrust in kg(f) vs RPM, 15 points; see docs/reference/equations.md section 1), converted to
N with 1 kgf = 9.80665 N exactly. The thesis line T = 0.0003*RPM - 0.334 kgf (equations.md 1)
is compared with the least-squares line.

Also: the constructed Tyto log calib/tests/data/tyto_log_kgf.csv averaged per ESC step
(weighted least squares with 1/SE^2 weights normalised to mean 1).

Methods (the same definitions the Rust code documents in calib/src/stats.rs):
  statsmodels OLS / WLS: params, bse, conf_int(0.05), rsquared (statsmodels gives the
  uncentred R^2 for models without a constant), llf, aic, bic; AICc = aic + 2k(k+1)/(n-k-1);
  get_influence() (OLSInfluence on the whitened design): hat_matrix_diag, resid_studentized_internal/external, cooks_distance,
  ess_press; durbin_watson; get_prediction().summary_frame() for 95 % intervals;
  RLM(HuberT(1.345)) with MAD scale for the robust refit (tol 1e-13 so the fixed point is
  reached); power law c*n^m by scipy.optimize.least_squares (tight tolerances) with the
  covariance s^2 (J^T J)^-1.
Run from the repository root:
  pip install numpy statsmodels scipy
  python3 scripts/reference/calib_reference.py
Writes testdata/reference/calib/thesis_rig_reference.json and tyto_log_wls_reference.json.
"""
import csv
import json
import math
import platform

import numpy as np
import scipy
import scipy.optimize
import scipy.stats
import statsmodels
import statsmodels.api as sm
from statsmodels.stats.outliers_influence import OLSInfluence
from statsmodels.stats.stattools import durbin_watson

KGF = 9.80665
RIG = "testdata/thesis/calibration_rig_rpm_thrust.csv"
OUT = "testdata/reference/calib/"
PRED_RPM = [2000.0, 5000.0, 6979.0, 9900.0, 12000.0]

MODELS = {
    "linear": [0, 1],
    "quadratic": [0, 1, 2],
    "linear-square": [1, 2],
    "square": [2],
}


def read_rig(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    rpm = np.array([float(r["rpm"]) for r in rows])
    thrust_n = np.array([float(r["thrust_kg"]) for r in rows]) * KGF
    return rpm, thrust_n


def aicc(aic, n, k):
    return aic + 2.0 * k * (k + 1.0) / (n - k - 1.0)


def influence(res, x, y, w, k):
    """statsmodels OLSInfluence for OLS; for WLS (which it does not handle) the same
    formulas on the whitened problem sqrt(W)X, sqrt(W)y, hat from its QR."""
    if np.all(w == 1.0):
        infl = OLSInfluence(res)
        return {"press_n2": float(infl.ess_press),
                "leverage": infl.hat_matrix_diag.tolist(),
                "studentized_internal": infl.resid_studentized_internal.tolist(),
                "studentized_external": infl.resid_studentized_external.tolist(),
                "cooks_d": infl.cooks_distance[0].tolist()}
    sw = np.sqrt(w)
    q, _ = np.linalg.qr(x * sw[:, None])
    h = np.sum(q ** 2, axis=1)
    e = sw * (y - res.fittedvalues)
    n = len(y)
    s2 = float(np.sum(e ** 2)) / (n - k)
    r = e / np.sqrt(s2 * (1 - h))
    s2i = ((n - k) * s2 - e ** 2 / (1 - h)) / (n - k - 1)
    return {"press_n2": float(np.sum((e / (1 - h)) ** 2)),
            "leverage": h.tolist(),
            "studentized_internal": r.tolist(),
            "studentized_external": (e / np.sqrt(s2i * (1 - h))).tolist(),
            "cooks_d": (r ** 2 * h / (k * (1 - h))).tolist()}


def linear_model(rpm, y, powers, weights=None):
    x = np.column_stack([rpm ** p for p in powers])
    if weights is None:
        res = sm.OLS(y, x).fit()
    else:
        res = sm.WLS(y, x, weights=weights).fit()
    n, k = len(y), len(powers)
    w = np.ones(n) if weights is None else weights
    ybar = np.sum(w * y) / np.sum(w)
    sse = float(np.sum(w * (y - res.fittedvalues) ** 2))
    out = {
        "terms": ["1" if p == 0 else ("rpm" if p == 1 else f"rpm^{p}") for p in powers],
        "coefficients": res.params.tolist(),
        "std_errors": res.bse.tolist(),
        "ci95_low": res.conf_int(0.05)[:, 0].tolist(),
        "ci95_high": res.conf_int(0.05)[:, 1].tolist(),
        "covariance": res.cov_params().tolist(),
        "r2_statsmodels": float(res.rsquared),
        "r2_centred": 1.0 - sse / float(np.sum(w * (y - ybar) ** 2)),
        "r2_uncentred": 1.0 - sse / float(np.sum(w * y ** 2)),
        "sse_n2": sse,
        "rmse_n": math.sqrt(sse / n),
        "residual_std_error_n": math.sqrt(res.mse_resid),
        "residual_variance_n2": float(res.mse_resid),
        "log_likelihood": float(res.llf),
        "aic": float(res.aic),
        "aicc": aicc(float(res.aic), n, k),
        "bic": float(res.bic),
        **influence(res, x, y, w, k),
        "durbin_watson": float(durbin_watson(np.sqrt(w) * res.resid)),
        "t_quantile": float(scipy.stats.t.ppf(0.975, n - k)),
        "dof": int(n - k),
    }
    xp = np.column_stack([np.array(PRED_RPM) ** p for p in powers])
    pr = res.get_prediction(xp).summary_frame(alpha=0.05)
    out["prediction"] = [
        {"rpm": r, "thrust_n": float(m), "ci_low_n": float(cl), "ci_high_n": float(ch),
         "pi_low_n": float(pl), "pi_high_n": float(ph)}
        for r, m, cl, ch, pl, ph in zip(PRED_RPM, pr["mean"], pr["mean_ci_lower"],
                                        pr["mean_ci_upper"], pr["obs_ci_lower"], pr["obs_ci_upper"])
    ]
    if weights is None:
        rlm = sm.RLM(y, x, M=sm.robust.norms.HuberT(t=1.345)).fit(scale_est="mad", tol=1e-13, maxiter=1000, conv="coefs")
        out["huber"] = {
            "coefficients": rlm.params.tolist(),
            "weights": rlm.weights.tolist(),
            "scale_n": float(rlm.scale),
        }
    return out


def power_model(rpm, y):
    s = rpm.max()
    u = rpm / s
    start = np.polyfit(np.log(u), np.log(y), 1)
    a0, m0 = math.exp(start[1]), start[0]
    fun = lambda th: th[0] * u ** th[1] - y
    sol = scipy.optimize.least_squares(fun, [a0, m0], xtol=1e-15, ftol=1e-15, gtol=1e-15, method="lm")
    a, m = sol.x
    c = a * s ** (-m)
    n, k = len(y), 2
    resid = y - c * rpm ** m
    sse = float(np.sum(resid ** 2))
    s2 = sse / (n - k)
    j = np.column_stack([rpm ** m, c * rpm ** m * np.log(rpm)])
    q, r = np.linalg.qr(j)
    rinv = np.linalg.inv(r)
    cov = s2 * rinv @ rinv.T
    hat = np.sum(q ** 2, axis=1)
    se = np.sqrt(np.diag(cov))
    t = float(scipy.stats.t.ppf(0.975, n - k))
    llf = -n / 2.0 * (math.log(2 * math.pi) + math.log(sse / n) + 1.0)
    aic = -2 * llf + 2 * k
    sresid = resid / (math.sqrt(s2) * np.sqrt(1 - hat))
    out = {
        "terms": ["c", "m"],
        "coefficients": [float(c), float(m)],
        "std_errors": se.tolist(),
        "ci95_low": (np.array([c, m]) - t * se).tolist(),
        "ci95_high": (np.array([c, m]) + t * se).tolist(),
        "covariance": cov.tolist(),
        "r2_centred": 1.0 - sse / float(np.sum((y - y.mean()) ** 2)),
        "r2_uncentred": 1.0 - sse / float(np.sum(y ** 2)),
        "sse_n2": sse,
        "rmse_n": math.sqrt(sse / n),
        "residual_variance_n2": s2,
        "log_likelihood": llf,
        "aic": aic,
        "aicc": aicc(aic, n, k),
        "bic": -2 * llf + k * math.log(n),
        "press_n2": float(np.sum((resid / (1 - hat)) ** 2)),
        "durbin_watson": float(durbin_watson(resid)),
        "t_quantile": t,
        "dof": n - k,
        "leverage": hat.tolist(),
        "studentized_internal": sresid.tolist(),
        "cooks_d": (sresid ** 2 * hat / (k * (1 - hat))).tolist(),
    }
    pred = []
    for rr in PRED_RPM:
        g = np.array([rr ** m, c * rr ** m * math.log(rr)])
        vm = float(g @ cov @ g)
        f = c * rr ** m
        pred.append({"rpm": rr, "thrust_n": f, "ci_low_n": f - t * math.sqrt(vm),
                     "ci_high_n": f + t * math.sqrt(vm), "pi_low_n": f - t * math.sqrt(vm + s2),
                     "pi_high_n": f + t * math.sqrt(vm + s2)})
    out["prediction"] = pred
    return out


def thesis_line(rpm, y, lin):
    law = (0.0003 * rpm - 0.334) * KGF
    sse = float(np.sum((y - law) ** 2))
    n, p = len(y), 2
    f = (sse - lin["sse_n2"]) / p / lin["residual_variance_n2"]
    return {
        "expression": "0.0003*rpm - 0.334",
        "unit": "kgf",
        "sse_n2": sse,
        "least_squares_sse_n2": lin["sse_n2"],
        "f_statistic": f,
        "p_value": float(scipy.stats.f.sf(f, p, n - p)),
    }


def tyto_steps(path):
    """Averages the constructed Tyto log per ESC step (empty thrust cells skipped)."""
    with open(path, encoding="utf-8-sig", newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    i_esc = head.index("ESC signal (\u00b5s)")
    i_t = head.index("Thrust (kgf)")
    i_n = head.index("Motor Electrical Speed (RPM)")
    groups = []
    for r in rows[1:]:
        if not r or r[i_t] == "" or r[i_n] == "":
            continue
        if groups and groups[-1][0] == r[i_esc]:
            groups[-1][1].append((float(r[i_n]), float(r[i_t]) * KGF))
        else:
            groups.append((r[i_esc], [(float(r[i_n]), float(r[i_t]) * KGF)]))
    rpm = np.array([np.mean([a for a, _ in g]) for _, g in groups])
    thrust = np.array([np.mean([b for _, b in g]) for _, g in groups])
    se = np.array([np.std([b for _, b in g], ddof=1) / math.sqrt(len(g)) for _, g in groups])
    w = 1.0 / se ** 2
    return rpm, thrust, se, w / w.mean()


def main():
    versions = {"python": platform.python_version(), "numpy": np.__version__,
                "scipy": scipy.__version__, "statsmodels": statsmodels.__version__}
    rpm, y = read_rig(RIG)
    models = {name: linear_model(rpm, y, p) for name, p in MODELS.items()}
    models["power"] = power_model(rpm, y)
    ranking = sorted(models, key=lambda k: models[k]["aicc"])
    lin = models["linear"]
    doc = {
        "source": RIG + " (Saputra 2011, thesis Table 6.38); thrust kgf -> N x 9.80665",
        "generator": "scripts/reference/calib_reference.py",
        "versions": versions,
        "n": int(len(y)),
        "rpm": rpm.tolist(),
        "thrust_n": y.tolist(),
        "linear_kgf": {"slope_kgf_per_rpm": lin["coefficients"][1] / KGF,
                       "intercept_kgf": lin["coefficients"][0] / KGF},
        "models": models,
        "aicc_ranking": ranking,
        "thesis_line": thesis_line(rpm, y, lin),
    }
    with open(OUT + "thesis_rig_reference.json", "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    trpm, tt, tse, tw = tyto_steps("calib/tests/data/tyto_log_kgf.csv")
    wls = {
        "source": "calib/tests/data/tyto_log_kgf.csv (CONSTRUCTED sample, scripts/reference/make_rig_samples.py), averaged per ESC step",
        "generator": "scripts/reference/calib_reference.py",
        "versions": versions,
        "rpm": trpm.tolist(),
        "thrust_n": tt.tolist(),
        "thrust_se_n": tse.tolist(),
        "weights": tw.tolist(),
        "square_weighted": linear_model(trpm, tt, [2], weights=tw),
        "quadratic_unweighted": linear_model(trpm, tt, [0, 1, 2]),
    }
    with open(OUT + "tyto_log_wls_reference.json", "w") as f:
        json.dump(wls, f, indent=1)
        f.write("\n")
    print("linear:", lin["coefficients"], "kgf:", doc["linear_kgf"], "R2", lin["r2_statsmodels"])
    print("AICc ranking:", [(k, round(models[k]["aicc"], 4)) for k in ranking])
    print("thesis line:", doc["thesis_line"])


if __name__ == "__main__":
    main()
