//! Speed of the viewshed and the per-azimuth profiles on the Jacksboro DEM
//! (344 x 403 cells) from its centre cell, the stage's default site.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use turret_terrain::ranges::{azimuth_profile, azimuths};
use turret_terrain::viewshed::Viewshed;
use turret_terrain::{Dem, Earth, PlacedSite, Site};

fn jacksboro() -> (Dem, Earth, PlacedSite) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/terrain/jacksboro_fault_dem.asc");
    let dem = Dem::read_asc(&path).expect("DEM asset");
    let earth = Earth::new(Earth::STANDARD_K).unwrap();
    let site = Site::new(
        dem.cell_centre(dem.nrows() / 2, dem.ncols() / 2),
        Site::TOWER_HEIGHT_M,
    );
    let placed = PlacedSite::new(&dem, site).unwrap();
    (dem, earth, placed)
}

fn bench(c: &mut Criterion) {
    let (dem, earth, site) = jacksboro();
    let mut g = c.benchmark_group("jacksboro");
    g.sample_size(10);
    g.bench_function("viewshed", |b| {
        b.iter(|| black_box(Viewshed::compute(&dem, &earth, &site)))
    });
    g.bench_function("profiles_360", |b| {
        b.iter(|| {
            let profiles: Vec<_> = azimuths(360)
                .into_iter()
                .map(|az| azimuth_profile(&dem, &earth, &site, az))
                .collect();
            black_box(profiles)
        })
    });
    g.bench_function("read_asc", |b| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/terrain/jacksboro_fault_dem.asc");
        b.iter(|| black_box(Dem::read_asc(&path).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
