//! The stage end to end on the quick profile of the real TOML, its
//! parameter validation, and the input files it reads before running.

use super::*;
use turret_pipeline::testing::{quick_params as quick, repo_root, run_quick};

fn quick_params() -> Params {
    quick::<TerrainMasking>()
}

fn loaded_params() -> Params {
    let mut p = quick_params();
    p.splat = SplatMode::Off;
    params::load_inputs(&mut p, &repo_root()).expect("the shipped DEM loads");
    p
}

#[test]
fn terrain_masking_stage_runs_on_quick_profile() {
    let run = run_quick::<TerrainMasking>();
    for id in ["masking-shortens-detection", "first-detected-still-reaches"] {
        assert!(
            matches!(run.claims.get(id), Some(Reproduced::Holds { .. })),
            "{id} not reported: {:?}",
            run.claims
        );
    }
    // SPLAT! is judged where it is installed, and is "not run", saying how
    // to get it, where it is not.
    let splat = run.claims.get("splat-agreement");
    if turret_terrain::splat::version(&quick_params().splat_program).is_ok() {
        assert!(matches!(splat, Some(Reproduced::Holds { .. })), "{splat:?}");
    } else {
        assert!(
            matches!(splat, Some(Reproduced::NotRun { reason }) if reason.contains("tools/splat-install.sh")),
            "{splat:?}"
        );
    }
    run.assert_wrote(&[
        "viewshed.csv",
        "ranges.parquet",
        "splat_agreement.csv",
        "summary.csv",
        "fig-terrain-masking.png",
        "fig-terrain-masking.svg",
    ]);
    // The raster goes into the SVG as one image, not a rectangle per pixel.
    let svg = std::fs::metadata(run.dir.path().join("fig-terrain-masking.svg")).unwrap();
    assert!(svg.len() < 3_000_000, "SVG of {} bytes", svg.len());
}

#[test]
fn terrain_masking_toml_params_validate() {
    quick_params().validate().expect("quick profile is valid");
}

#[test]
fn terrain_masking_rejects_bad_params_naming_the_field() {
    let base = quick_params();
    let cases: &[turret_pipeline::testing::BrokenRule<Params>] = &[
        ("antenna_height_m", |p| p.antenna_height_m = -1.0),
        ("drone_heights_m[1]", |p| p.drone_heights_m[1] = -5.0),
        ("drone_heights_m[0]", |p| p.drone_heights_m[0] = f64::NAN),
        ("drone_heights_m", |p| p.drone_heights_m = vec![10.0; 17]),
        ("drone_heights_m", |p| p.drone_heights_m.clear()),
        ("claim_height_m", |p| p.claim_height_m = 45.0),
        ("k", |p| p.k = 0.0),
        ("n_azimuths", |p| p.n_azimuths = 1_000_000),
        ("n_azimuths", |p| p.n_azimuths = 0),
        ("brute_force_cells", |p| p.brute_force_cells = 10_000_000),
        ("figure_pixels", |p| p.figure_pixels = 100_000),
        ("mesh_stride", |p| p.mesh_stride = 0),
        ("site_lat_deg", |p| p.site_lat_deg = 95.0),
        ("dem", |p| p.dem = String::new()),
    ];
    turret_pipeline::testing::assert_rejects_each(&base, cases);
}

/// `load_inputs` on `quick` params edited by `edit`, with the DEM text `dem`
/// in a temp file (when given).
fn load_with(dem: Option<&str>, edit: impl FnOnce(&mut Params)) -> Result<Params, Invalid> {
    let dir = tempfile::tempdir().unwrap();
    let mut p = quick_params();
    p.splat = SplatMode::Off;
    if let Some(text) = dem {
        let path = dir.path().join("bad.asc");
        std::fs::write(&path, text).unwrap();
        p.dem = path.display().to_string();
    }
    edit(&mut p);
    params::load_inputs(&mut p, &repo_root()).map(|()| p)
}

fn asc(body: &str) -> String {
    format!(
        "ncols 3\nnrows 2\nxllcorner -84.5\nyllcorner 36.5\ncellsize 0.000833333333\nNODATA_value -9999\n{body}"
    )
}

#[test]
fn bad_dem_files_are_refused_naming_the_field_and_file() {
    for (body, says) in [
        ("1 2 3\n4 5\n", "truncated"),
        ("1 2 3 4\n5 6\n", "wrong size"),
        ("1 2 3\n4 NaN 6\n", "not finite"),
        ("1 2 3\n4 -9999 6\n", "no-data"),
    ] {
        let e = load_with(Some(&asc(body)), |_| {}).expect_err(body);
        assert_eq!(e.field, "dem", "{e:?}");
        assert!(e.rule.contains("bad.asc"), "names the file: {e:?}");
        assert!(
            e.rule.to_lowercase().contains(says),
            "{body:?} should say {says}: {e:?}"
        );
    }
    let e = load_with(None, |p| p.dem = "no/such/dem.asc".into()).unwrap_err();
    assert!(
        e.field == "dem" && e.rule.contains("no/such/dem.asc"),
        "{e:?}"
    );
}

#[test]
fn a_site_outside_the_dem_is_refused() {
    let e = load_with(None, |p| p.site_lon_deg = -80.0).unwrap_err();
    assert_eq!(e.field, "site_lon_deg");
    assert!(e.rule.contains("outside"), "{e:?}");
}

#[test]
fn required_splat_that_is_missing_is_refused() {
    let e = load_with(None, |p| {
        p.splat = SplatMode::Required;
        p.splat_program = "no-such-splat-binary".into();
    })
    .unwrap_err();
    assert_eq!(e.field, "splat");
    let p = load_with(None, |p| {
        p.splat = SplatMode::Auto;
        p.splat_program = "no-such-splat-binary".into();
    })
    .unwrap();
    assert!(
        matches!(&p.inputs.splat, params::SplatAvailability::NotRun(w) if w.contains("not installed"))
    );
}

#[test]
fn loading_records_the_dem_checksum() {
    let p = loaded_params();
    assert_eq!(p.inputs.dem_sha256.len(), 64);
    let json = serde_json::to_value(&p).unwrap();
    assert_eq!(json["inputs"]["dem_sha256"], p.inputs.dem_sha256.as_str());
}

#[test]
fn height_colours_run_from_strong_to_pale() {
    // The lowest drone gets the darkest colour and each class is distinct.
    let c: Vec<_> = (0..4).map(|i| figures::height_colour(i, 4)).collect();
    assert!(c.windows(2).all(|w| w[0].1 < w[1].1), "{c:?}");
    assert_eq!(figures::lowest_visible(&[10.0, 30.0], 20.0), Some(1));
    assert_eq!(figures::lowest_visible(&[10.0, 30.0], 31.0), None);
    assert_eq!(
        figures::lowest_visible(&[10.0, 30.0], f64::NEG_INFINITY),
        Some(0)
    );
}
