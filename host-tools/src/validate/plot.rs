//! The drag-against-speed figure of `wigbench validate`, drawn with the shared plot helpers
//! (`crate::plot`): measured drag per segment (markers, with a ±uncertainty band when the
//! replay gave one), the predicted total, Savitsky hydrodynamic and aerodynamic drag as curves,
//! the speed ranges inside Savitsky's range shaded, and a lower panel with the deviation in %
//! of the measured drag. Speed in knots (the thesis's unit), drag in N.

use std::path::Path;

use crate::plot::{Band, Figure, PALETTE, Panel, PlotError, Series, Shade, Style};

use super::Comparison;
use super::curves::DragCurves;

/// Split a curve at its NaN gaps into runs of finite points (so that no line bridges a speed
/// range without an equilibrium).
fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for &p in points {
        if p.0.is_finite() && p.1.is_finite() {
            cur.push(p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn curve(label: &str, points: &[(f64, f64)], style: Style, colour: (u8, u8, u8)) -> Vec<Series> {
    runs(points)
        .into_iter()
        .enumerate()
        .map(|(i, pts)| Series {
            label: if i == 0 {
                label.to_owned()
            } else {
                String::new()
            },
            points: pts,
            style,
            colour,
        })
        .collect()
}

/// Build the figure.
pub fn figure(curves: &DragCurves, rows: &[Comparison]) -> Figure {
    let mut main = Panel {
        x_label: "speed (kn)".to_owned(),
        y_label: "drag (N)".to_owned(),
        ..Panel::default()
    };
    for (i, &(x0, x1)) in curves.valid_ranges_kn.iter().enumerate() {
        main.shades.push(Shade {
            label: if i == 0 {
                "inside Savitsky's range".to_owned()
            } else {
                String::new()
            },
            x0,
            x1,
            colour: PALETTE[2],
        });
    }
    let with_u: Vec<(f64, f64, f64)> = curves
        .measured
        .iter()
        .filter_map(|&(v, d, u)| u.map(|u| (v, d - u, d + u)))
        .collect();
    if with_u.len() >= 2 {
        main.bands.push(Band {
            label: "measured ± uncertainty".to_owned(),
            points: with_u,
            colour: PALETTE[0],
            opacity: 0.15,
        });
    }
    main.series.extend(curve(
        "predicted total",
        &curves.predicted,
        Style::Line(2),
        PALETTE[1],
    ));
    main.series.extend(curve(
        "Savitsky hydrodynamic (all weight on hull)",
        &curves.hydro,
        Style::Dashed(1),
        PALETTE[3],
    ));
    if !curves.aero.is_empty() {
        main.series.extend(curve(
            "aerodynamic (drag area)",
            &curves.aero,
            Style::Dashed(1),
            PALETTE[4],
        ));
    }
    main.series.push(Series {
        label: "measured (free running)".to_owned(),
        points: curves.measured.iter().map(|&(v, d, _)| (v, d)).collect(),
        style: Style::Markers(4),
        colour: PALETTE[0],
    });
    let deviations: Vec<(f64, f64)> = curves
        .measured
        .iter()
        .zip(rows)
        .filter_map(|(m, r)| r.deviation_pct().map(|p| (m.0, p)))
        .collect();
    let lower = (!deviations.is_empty()).then(|| Panel {
        x_label: "speed (kn)".to_owned(),
        y_label: "predicted − measured (%)".to_owned(),
        series: vec![Series {
            label: String::new(),
            points: deviations,
            style: Style::Markers(3),
            colour: PALETTE[1],
        }],
        shades: main
            .shades
            .iter()
            .map(|s| Shade {
                label: String::new(),
                ..s.clone()
            })
            .collect(),
        zero_line: true,
        ..Panel::default()
    });
    Figure {
        title: "Drag against speed: free running vs Savitsky prediction".to_owned(),
        size: (900, 700),
        main,
        lower,
    }
}

/// Draw the figure to `path` (`.svg` or `.png`).
pub fn write_plot(path: &Path, curves: &DragCurves, rows: &[Comparison]) -> Result<(), PlotError> {
    figure(curves, rows).render(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_split_at_gaps() {
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (3.0, 3.0),
            (4.0, 4.0),
            (5.0, f64::NAN),
        ];
        assert_eq!(
            runs(&pts),
            vec![vec![(1.0, 1.0)], vec![(3.0, 3.0), (4.0, 4.0)]]
        );
        let s = curve("x", &pts, Style::Line(1), PALETTE[0]);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].label, "x");
        assert!(s[1].label.is_empty());
        assert!(runs(&[(f64::NAN, 1.0)]).is_empty());
    }
}
