use firmware_core::aero::loads::ForceSegments;
fn main() -> Result<(), aero::Error> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../testdata/thesis");
    for segs in [ForceSegments::Spanwise, ForceSegments::All] {
        let pts = aero::validate::run(&dir, (8, 16), segs, aero::Method::Image)?;
        println!("{segs:?}");
        for (l, n, m, t) in aero::validate::summary(&pts) {
            println!(
                "  {l:<40} n={n:<3} model {:6.1}%  thesis {:6.1}%",
                100.0 * m,
                100.0 * t
            );
        }
        for p in pts.iter().filter(|p| p.alpha_deg == 4.0) {
            println!(
                "   {} {} AR {} h {} he {} a {}: exp {:.4} model {:.4} thesis {:?}",
                p.table,
                p.coefficient,
                p.aspect_ratio,
                p.h_over_c,
                p.endplate_he_over_c,
                p.alpha_deg,
                p.experiment,
                p.model,
                p.thesis_vlm
            );
        }
    }
    Ok(())
}
