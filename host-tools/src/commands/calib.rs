//! `wigbench calib`: fit a thrust-rig sweep (`calib fit`), write the thesis line or any law
//! as a calibration (`calib fit --fixed`), and apply a calibration (`calib apply`).
//! Thin: flags -> `calib` library objects -> report; the maths lives in the `calib` crate and
//! the plotting in `wigbench::plot`.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use calib::file::{CalibFile, Provenance, display_path};
use calib::fit::{Fit, FitInput};
use calib::fixed::{FixedLaw, parse_law};
use calib::select::compare;
use calib::units::{ForceUnit, SpeedUnit};
use calib::{FitOptions, ModelKind, ReadOptions, RigData, read_rig_file, report};
use wigbench::plot::{Band, Figure, PALETTE, Panel, Series, Shade, Style};

/// Flags of `wigbench calib`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Fit a thrust law to a rig sweep and write calib.toml.
    Fit(Box<FitArgs>),
    /// Thrust and its 95 % prediction interval at given RPM from a calib.toml.
    Apply(ApplyArgs),
}

#[derive(clap::Args)]
struct FitArgs {
    /// Rig file: plain CSV (`rpm,thrust_kg`), Tyto/RCbenchmark log or Tyto database export.
    rig: Option<PathBuf>,
    /// Model: linear, quadratic, linear-square, square, power, or auto (lowest AICc).
    #[arg(long, default_value = "auto")]
    model: String,
    /// RPM column (name with or without its unit); needed when several speed columns have data.
    #[arg(long)]
    rpm_column: Option<String>,
    /// Thrust column.
    #[arg(long)]
    thrust_column: Option<String>,
    /// Units overriding the header, comma separated: a speed unit (rpm, rev/s, rad/s) and/or a
    /// force unit (N, kgf, kg, gf, lbf). With --fixed: the unit of the expression.
    #[arg(long, value_delimiter = ',')]
    units: Vec<String>,
    /// Column whose consecutive equal values form one throttle step (default `ESC signal`).
    #[arg(long)]
    step_column: Option<String>,
    /// Do not average throttle steps.
    #[arg(long)]
    no_average: bool,
    /// Weight steps by 1/SE² of their mean thrust.
    #[arg(long)]
    weighted: bool,
    /// Huber IRLS refit (down-weighted points are listed, never dropped).
    #[arg(long)]
    robust: bool,
    /// Multiply thrust by −1 (stands that log pull as negative).
    #[arg(long)]
    negate_thrust: bool,
    /// Write the calibration here (calib.toml).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write a plot (.svg or .png): points, fit, confidence and prediction bands, residuals.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    json: bool,
    /// Compare a hand-given law with the fit, e.g. "0.0003*rpm - 0.334" (input thrust unit).
    #[arg(long)]
    compare: Vec<String>,
    /// Write this law as the calibration instead of fitting, e.g. "0.0003*rpm - 0.334".
    #[arg(long)]
    fixed: Option<String>,
    /// Valid RPM range MIN,MAX (for --fixed without a rig file, or to override it).
    #[arg(long, value_delimiter = ',', num_args = 1)]
    rpm_range: Vec<f64>,
}

#[derive(clap::Args)]
struct ApplyArgs {
    /// Calibration file (calib.toml).
    calibration: PathBuf,
    /// RPM values, comma separated (mechanical rev/min).
    #[arg(long, value_delimiter = ',', required = true)]
    rpm: Vec<f64>,
    /// One JSON object per RPM (JSON lines).
    #[arg(long)]
    json: bool,
}

/// Run `wigbench calib`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Command::Fit(a) => fit(*a),
        Command::Apply(a) => apply(a),
    }
}

fn parse_units(tokens: &[String]) -> anyhow::Result<(Option<SpeedUnit>, Option<ForceUnit>)> {
    let mut speed = None;
    let mut force = None;
    for t in tokens.iter().filter(|t| !t.trim().is_empty()) {
        if let Some(s) = SpeedUnit::parse(t) {
            speed = Some(s);
        } else if let Some(f) = ForceUnit::parse(t) {
            force = Some(f);
        } else {
            bail!(
                "--units: unknown unit `{t}`; speed: {}; force: {}",
                calib::units::SPEED_UNITS_KNOWN,
                calib::units::FORCE_UNITS_KNOWN
            );
        }
    }
    Ok((speed, force))
}

fn rpm_range(v: &[f64]) -> anyhow::Result<Option<(f64, f64)>> {
    match v {
        [] => Ok(None),
        [lo, hi] if lo.is_finite() && hi.is_finite() && *lo >= 0.0 && lo <= hi => {
            Ok(Some((*lo, *hi)))
        }
        _ => bail!("--rpm-range needs MIN,MAX with 0 <= MIN <= MAX"),
    }
}

fn fit(a: FitArgs) -> anyhow::Result<()> {
    let (speed_unit, force_unit) = parse_units(&a.units)?;
    let range = rpm_range(&a.rpm_range)?;
    let opts = ReadOptions {
        rpm_column: a.rpm_column.clone(),
        thrust_column: a.thrust_column.clone(),
        speed_unit,
        // With --fixed the units name the expression, not the file.
        force_unit: if a.fixed.is_some() { None } else { force_unit },
        step_column: a.step_column.clone(),
        no_averaging: a.no_average,
        negate_thrust: a.negate_thrust,
    };
    let data = match &a.rig {
        Some(p) => Some(read_rig_file(p, &opts)?),
        None => None,
    };
    if let Some(expr) = &a.fixed {
        return write_fixed(&a, expr, force_unit, range, data.as_ref());
    }
    let Some(data) = data else {
        bail!("calib fit needs a rig file (or --fixed EXPR with --rpm-range MIN,MAX)");
    };
    let fopts = FitOptions {
        weights: if a.weighted {
            Some(data.inverse_variance_weights()?)
        } else {
            None
        },
        robust: a.robust,
    };
    let rpm = data.rpm();
    let t = data.thrust_n();
    let lines: Vec<u64> = data.points.iter().map(|p| p.line).collect();
    let inp = FitInput {
        path: &data.meta.path,
        rpm: &rpm,
        thrust_n: &t,
        lines: &lines,
    };
    let cmp = compare(&inp, &fopts)?;
    let selected: Fit = if a.model.trim() == "auto" {
        cmp.best().cloned().context("no model could be fitted")?
    } else {
        let m = ModelKind::parse(&a.model)?;
        match cmp.get(m) {
            Some(f) => f.clone(),
            None => calib::fit(&inp, m, &fopts)?,
        }
    };
    let law_unit = data.meta.force_unit;
    let laws = a
        .compare
        .iter()
        .map(|e| parse_law(e, law_unit))
        .collect::<Result<Vec<_>, _>>()?;
    let mut fit_for_file = selected.clone();
    if let Some((lo, hi)) = range {
        fit_for_file.rpm_range = [lo, hi];
    }
    let rep = report::build(&fit_for_file, &data, &cmp, &laws);
    if a.json {
        println!("{}", serde_json::to_string(&rep)?);
    } else {
        print!("{}", report::text(&rep, &fit_for_file, &data));
    }
    if let Some(out) = &a.out {
        let mut prov = Provenance::now(
            Some(display_path(&data.meta.path)),
            Some(data.meta.sha256.clone()),
        );
        prov.input_thrust_unit = Some(data.meta.force_unit.label().into());
        prov.robust = a.robust;
        prov.weighted = a.weighted;
        CalibFile::from_fit(&fit_for_file, prov).save(out)?;
        if !a.json {
            println!("\nwrote {}", out.display());
        }
    }
    if let Some(p) = &a.plot {
        fit_figure(&fit_for_file, &data, &laws).render(p)?;
        if !a.json {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn write_fixed(
    a: &FitArgs,
    expr: &str,
    unit: Option<ForceUnit>,
    range: Option<(f64, f64)>,
    data: Option<&RigData>,
) -> anyhow::Result<()> {
    let unit = match (unit, data) {
        (Some(u), _) => u,
        (None, Some(d)) => d.meta.force_unit,
        (None, None) => {
            bail!("--fixed needs --units (the thrust unit of the expression, e.g. kgf)")
        }
    };
    let law = parse_law(expr, unit)?;
    let (lo, hi) = match (range, data) {
        (Some(r), _) => r,
        (None, Some(d)) => d.rpm_range(),
        (None, None) => bail!("--fixed without a rig file needs --rpm-range MIN,MAX"),
    };
    let prov = match data {
        Some(d) => Provenance::now(
            Some(display_path(&d.meta.path)),
            Some(d.meta.sha256.clone()),
        ),
        None => Provenance::now(None, None),
    };
    let file = CalibFile::from_fixed(&law, lo, hi, prov);
    // Validate exactly as a loader would.
    file.to_calibration(Path::new("<fixed>"))?;
    let comparison = data.map(|d| fixed_vs_fit(&law, d)).transpose()?;
    if a.json {
        let v = serde_json::json!({
            "model": "fixed",
            "expression": expr,
            "terms": file.calibration.terms,
            "coefficients": file.calibration.coefficients,
            "rpm_range": [lo, hi],
            "units": {"thrust": "N", "speed": "rev/min", "expression_thrust": unit.label()},
            "compared_with_least_squares": comparison,
        });
        println!("{v}");
    } else {
        println!(
            "fixed law T = {expr} ({}), valid {lo} .. {hi} rev/min",
            unit.label()
        );
        for (t, (c, u)) in file.calibration.terms.iter().zip(
            file.calibration
                .coefficients
                .iter()
                .zip(&file.calibration.coefficient_units),
        ) {
            println!("  {t:<6} {c:.10e} {u}");
        }
        if let Some(c) = &comparison {
            println!(
                "  on {}: SSE {:.6} N² vs least-squares {} SSE {:.6} N² (ratio {:.4})",
                data.map(|d| d.meta.path.display().to_string())
                    .unwrap_or_default(),
                c.sse_n2,
                c.least_squares_model,
                c.least_squares_sse_n2,
                c.sse_ratio
            );
        }
    }
    if let Some(out) = &a.out {
        file.save(out)?;
        if !a.json {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

fn fixed_vs_fit(law: &FixedLaw, d: &RigData) -> anyhow::Result<report::LawComparison> {
    let rpm = d.rpm();
    let t = d.thrust_n();
    let lines: Vec<u64> = d.points.iter().map(|p| p.line).collect();
    let inp = FitInput {
        path: &d.meta.path,
        rpm: &rpm,
        thrust_n: &t,
        lines: &lines,
    };
    let cmp = compare(&inp, &FitOptions::default())?;
    let best = cmp.best().context("no model could be fitted")?;
    Ok(report::compare_law(law, d, &cmp, best))
}

fn fit_figure(fit: &Fit, data: &RigData, laws: &[FixedLaw]) -> Figure {
    let [lo, hi] = fit.rpm_range;
    let x0 = (lo - 0.1 * (hi - lo)).max(0.0);
    let x1 = hi + 0.1 * (hi - lo);
    let grid: Vec<f64> = (0..=200)
        .map(|i| x0 + (x1 - x0) * f64::from(i) / 200.0)
        .collect();
    let preds: Vec<_> = grid.iter().map(|&r| fit.predict(r)).collect();
    let mut series = vec![
        Series {
            label: format!("{} fit", fit.model.name()),
            points: preds.iter().map(|p| (p.rpm, p.thrust_n)).collect(),
            style: Style::Line(2),
            colour: PALETTE[0],
        },
        Series {
            label: "rig points".into(),
            points: data.points.iter().map(|p| (p.rpm, p.thrust_n)).collect(),
            style: Style::Markers(4),
            colour: (0, 0, 0),
        },
    ];
    for (i, law) in laws.iter().enumerate() {
        series.push(Series {
            label: format!("T = {} ({})", law.expression, law.unit.label()),
            points: grid.iter().map(|&r| (r, law.eval(r))).collect(),
            style: Style::Dashed(2),
            colour: PALETTE[(i + 1) % PALETTE.len()],
        });
    }
    let extrap = (0, 0, 0);
    Figure {
        title: format!(
            "Thrust calibration: {} ({})",
            fit.model.name(),
            fit.model.formula()
        ),
        size: (900, 700),
        main: Panel {
            x_label: "fan speed [rev/min]".into(),
            y_label: "thrust [N]".into(),
            series,
            bands: vec![
                Band {
                    label: "95 % prediction interval".into(),
                    points: preds
                        .iter()
                        .map(|p| (p.rpm, p.thrust_n - p.pi_half_n, p.thrust_n + p.pi_half_n))
                        .collect(),
                    colour: PALETTE[5],
                    opacity: 0.18,
                },
                Band {
                    label: "95 % confidence band".into(),
                    points: preds
                        .iter()
                        .map(|p| (p.rpm, p.thrust_n - p.ci_half_n, p.thrust_n + p.ci_half_n))
                        .collect(),
                    colour: PALETTE[0],
                    opacity: 0.35,
                },
            ],
            shades: vec![
                Shade {
                    label: "extrapolation".into(),
                    x0,
                    x1: lo,
                    colour: extrap,
                },
                Shade {
                    label: String::new(),
                    x0: hi,
                    x1,
                    colour: extrap,
                },
            ],
            zero_line: false,
        },
        lower: Some(Panel {
            x_label: "fan speed [rev/min]".into(),
            y_label: "residual [N]".into(),
            series: vec![Series {
                label: String::new(),
                points: fit.points.iter().map(|p| (p.rpm, p.residual_n)).collect(),
                style: Style::Markers(4),
                colour: PALETTE[1],
            }],
            zero_line: true,
            ..Panel::default()
        }),
    }
}

fn apply(a: ApplyArgs) -> anyhow::Result<()> {
    let cal = CalibFile::load(&a.calibration)?;
    if !a.json {
        println!(
            "{:>10} {:>12} {:>12} {:>12} {:>10}  flags",
            "rpm", "thrust [N]", "PI low [N]", "PI high [N]", "[kgf]"
        );
    }
    for &rpm in &a.rpm {
        let Some(t) = cal.thrust(rpm) else {
            bail!("--rpm: {rpm} is not a finite number");
        };
        let (lo, hi) = match t.pi_half_width_n {
            Some(h) => (Some(t.thrust_n - h), Some(t.thrust_n + h)),
            None => (None, None),
        };
        if a.json {
            let v = serde_json::json!({
                "rpm": rpm,
                "thrust_n": t.thrust_n,
                "pi_low_n": lo,
                "pi_high_n": hi,
                "extrapolated": t.flags.extrapolated,
                "clamped_to_zero": t.flags.clamped_to_zero,
            });
            println!("{v}");
        } else {
            let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.5}"));
            let mut flags = Vec::new();
            if t.flags.extrapolated {
                flags.push(format!(
                    "extrapolated (valid {} .. {})",
                    cal.rpm_min, cal.rpm_max
                ));
            }
            if t.flags.clamped_to_zero {
                flags.push("clamped to 0".into());
            }
            println!(
                "{rpm:>10} {:>12.5} {:>12} {:>12} {:>10.5}  {}",
                t.thrust_n,
                f(lo),
                f(hi),
                firmware_core::units::n_to_kgf(t.thrust_n),
                flags.join(", ")
            );
        }
    }
    Ok(())
}
