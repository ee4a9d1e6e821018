use std::f64::consts::PI;

use super::compute::alpha_samples;
use super::*;

fn quick_params() -> Params {
    turret_pipeline::testing::quick_params::<TwoDrones>()
}

#[test]
fn shipped_params_validate() {
    quick_params().validate().unwrap();
}

#[test]
fn bad_params_name_the_field() {
    let mut p = quick_params();
    p.r_hi = 1.5;
    assert_eq!(p.validate().unwrap_err().field, "r_hi");
    let mut p = quick_params();
    p.refine = vec![[1.5, 1.4, 0.01]];
    assert!(p.validate().unwrap_err().field.starts_with("refine[0]"));
    let mut p = quick_params();
    p.path_alphas.clear();
    assert_eq!(p.validate().unwrap_err().field, "path_alphas");
    let mut p = quick_params();
    p.panel_families.pop();
    assert_eq!(p.validate().unwrap_err().field, "panel_families");
    let mut p = quick_params();
    p.panel_families[1] = "spiral".into();
    assert_eq!(p.validate().unwrap_err().field, "panel_families[1]");
    let mut p = quick_params();
    p.reading_first_targets = vec![params::FirstTargetParam::Nearest];
    assert_eq!(p.validate().unwrap_err().field, "reading_first_targets[0]");
}

#[test]
fn alpha_samples_cover_the_range_and_the_refinement() {
    let p = quick_params();
    let s = alpha_samples(&p);
    assert_eq!(s.first().unwrap().0, 0.0);
    assert!((s.last().unwrap().0 - PI).abs() < 1e-12);
    assert!(s.windows(2).all(|w| w[0].0 < w[1].0));
    assert!(s.iter().any(|x| (x.0 - 1.445).abs() < 1e-9));
}

#[test]
fn bad_drone2_params_name_the_field() {
    let mut p = quick_params();
    p.placement_alphas.clear();
    assert_eq!(p.validate().unwrap_err().field, "placement_alphas");
    let mut p = quick_params();
    p.placement_alphas[2] = 0.0;
    assert_eq!(p.validate().unwrap_err().field, "placement_alphas[2]");
    let mut p = quick_params();
    p.placement_alphas[0] = 3.5;
    assert_eq!(p.validate().unwrap_err().field, "placement_alphas[0]");
    let mut p = quick_params();
    p.placement_scan_points = 3;
    assert_eq!(p.validate().unwrap_err().field, "placement_scan_points");
    let mut p = quick_params();
    p.further_factors.clear();
    assert_eq!(p.validate().unwrap_err().field, "further_factors");
    let mut p = quick_params();
    p.further_factors[1] = 1.0;
    let err = p.validate().unwrap_err();
    assert_eq!(err.field, "further_factors[1]");
    assert!(err.rule.contains("exceed 1"), "{}", err.rule);
    let mut p = quick_params();
    p.further_factors[0] = 0.5;
    assert_eq!(p.validate().unwrap_err().field, "further_factors[0]");
    let mut p = quick_params();
    p.printed_transition_heading = f64::NAN;
    assert_eq!(
        p.validate().unwrap_err().field,
        "printed_transition_heading"
    );
    let mut p = quick_params();
    p.printed_transition_heading = 4.0;
    assert_eq!(
        p.validate().unwrap_err().field,
        "printed_transition_heading"
    );
}

#[test]
fn bad_structure_params_name_the_field() {
    let mut p = quick_params();
    p.behind_alphas = vec![0.5, 2.0];
    assert_eq!(p.validate().unwrap_err().field, "behind_alphas[1]");
    let mut p = quick_params();
    p.behind_alphas.clear();
    assert_eq!(p.validate().unwrap_err().field, "behind_alphas");
    let mut p = quick_params();
    p.transition_check_alphas = vec![f64::NAN];
    assert_eq!(
        p.validate().unwrap_err().field,
        "transition_check_alphas[0]"
    );
    let mut p = quick_params();
    p.transition_check_headings = 1_000_000;
    assert_eq!(p.validate().unwrap_err().field, "transition_check_headings");
}
