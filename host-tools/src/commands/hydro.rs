//! `wigbench hydro`: planing-hull predictions (Savitsky 1964 long form).
//!
//! `wigbench hydro savitsky --vehicle vehicle.toml --speed 2:28:1kn [--json]`; every `[hull]`
//! parameter can also be given (or overridden) by flag, in SI or with a unit (`--beam 14ft`).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use wigbench::hydro::quantity::{Dim, parse, parse_speeds};
use wigbench::hydro::{HullParams, report};
use wigbench::vehicle::Vehicle;

/// Flags of `wigbench hydro`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Sub,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// Savitsky (1964) prismatic planing hull: trim, wetted lengths and drag per speed.
    Savitsky(Box<SavitskyArgs>),
}

/// Flags of `wigbench hydro savitsky`. Values accept units (e.g. `14ft`, `60000lb`, `40kn`).
#[derive(clap::Args)]
struct SavitskyArgs {
    /// vehicle.toml with a [hull] section (flags override it).
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Speeds: a range start:stop:step[unit] (e.g. 2:28:1kn) or a list a,b,c (m/s unless a
    /// unit is given).
    #[arg(long, alias = "speed-mps", required = true)]
    speed: String,
    /// Mass (kg, or with unit: lb, g).
    #[arg(long = "mass-kg", alias = "mass")]
    mass: Option<String>,
    /// Weight (N, or kgf, lbf, lb) instead of a mass.
    #[arg(long = "weight-n", alias = "weight", conflicts_with = "mass")]
    weight: Option<String>,
    /// Chine beam (m, or ft, in, cm).
    #[arg(long = "beam-m", alias = "beam")]
    beam: Option<String>,
    /// Deadrise (degrees, or rad).
    #[arg(long = "deadrise-deg", alias = "deadrise")]
    deadrise: Option<String>,
    /// LCG forward of the transom (m, or ft).
    #[arg(long = "lcg-m", alias = "lcg")]
    lcg: Option<String>,
    /// VCG above the keel (m, or ft).
    #[arg(long = "vcg-m", alias = "vcg")]
    vcg: Option<String>,
    /// Hull length available to the wetted keel (m, or ft).
    #[arg(long = "length-m", alias = "length")]
    length: Option<String>,
    /// Thrust-line inclination to the keel ε (degrees).
    #[arg(
        long = "thrust-angle-deg",
        alias = "thrust-angle",
        allow_hyphen_values = true
    )]
    thrust_angle: Option<String>,
    /// Thrust-line offset f, positive below the CG (m, or ft).
    #[arg(
        long = "thrust-offset-m",
        alias = "thrust-offset",
        allow_hyphen_values = true
    )]
    thrust_offset: Option<String>,
    /// Water density (kg/m3, or slug/ft3).
    #[arg(long)]
    rho: Option<String>,
    /// Kinematic viscosity (m2/s, or ft2/s).
    #[arg(long)]
    nu: Option<String>,
    /// Gravity (m/s2, or ft/s2).
    #[arg(long)]
    g: Option<String>,
    /// Friction line: ittc57 (default) or schoenherr.
    #[arg(long)]
    friction: Option<String>,
    /// Roughness allowance ΔC_f (Savitsky's tables: 0.0004).
    #[arg(long = "delta-cf")]
    delta_cf: Option<f64>,
    /// Moment balance: general (default, Savitsky eq. 35) or simple (all forces through the CG).
    #[arg(long)]
    equilibrium: Option<String>,
    /// Aerodynamic lift as a fraction of the weight (0 = all weight on the hull).
    #[arg(long = "lift-fraction")]
    lift_fraction: Option<f64>,
    /// Lift grows as V² and equals the weight at this speed (e.g. 30kn); overrides
    /// --lift-fraction.
    #[arg(long = "lift-takeoff-speed")]
    lift_takeoff_speed: Option<String>,
    /// Print one JSON object per speed instead of the table.
    #[arg(long)]
    json: bool,
}

fn quantity(v: &Option<String>, flag: &str, dim: Dim) -> anyhow::Result<Option<f64>> {
    v.as_deref()
        .map(|s| parse(s, dim).with_context(|| format!("--{flag}")))
        .transpose()
}

/// Run `wigbench hydro`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Sub::Savitsky(a) => savitsky(*a),
    }
}

fn savitsky(a: SavitskyArgs) -> anyhow::Result<()> {
    let mut params = match &a.vehicle {
        Some(path) => HullParams::from_vehicle(&Vehicle::load(path)?)?,
        None => HullParams::default(),
    };
    let flags = HullParams {
        mass_kg: quantity(&a.mass, "mass-kg", Dim::Mass)?,
        weight_n: quantity(&a.weight, "weight-n", Dim::Force)?,
        beam_m: quantity(&a.beam, "beam-m", Dim::Length)?,
        deadrise_deg: quantity(&a.deadrise, "deadrise-deg", Dim::AngleDeg)?,
        lcg_m: quantity(&a.lcg, "lcg-m", Dim::Length)?,
        vcg_m: quantity(&a.vcg, "vcg-m", Dim::Length)?,
        length_m: quantity(&a.length, "length-m", Dim::Length)?,
        thrust_angle_deg: quantity(&a.thrust_angle, "thrust-angle-deg", Dim::AngleDeg)?,
        thrust_offset_m: quantity(&a.thrust_offset, "thrust-offset-m", Dim::Length)?,
        rho_kg_m3: quantity(&a.rho, "rho", Dim::Density)?,
        nu_m2_s: quantity(&a.nu, "nu", Dim::Viscosity)?,
        g_m_s2: quantity(&a.g, "g", Dim::Acceleration)?,
        friction: a.friction.clone(),
        delta_cf: a.delta_cf,
        equilibrium: a.equilibrium.clone(),
        lift_fraction: a.lift_fraction,
        lift_takeoff_speed_mps: quantity(&a.lift_takeoff_speed, "lift-takeoff-speed", Dim::Speed)?,
    };
    params.override_with(&flags);
    let config = params.build()?;
    let speeds = parse_speeds(&a.speed).context("--speed")?;
    let results = config.sweep(&speeds);
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if a.json {
        report::write_json(&results, &mut out)?;
    } else {
        report::write_table(&results, &mut out)?;
    }
    out.flush()?;
    Ok(())
}
