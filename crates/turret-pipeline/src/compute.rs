//! [`ComputeContext`]: what a stage's `compute` may use besides its params —
//! the seed and profile, deterministic random streams, and progress bars for
//! its long loops.

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::config::Profile;

pub struct ComputeContext {
    stage: &'static str,
    profile: Profile,
    seed: u64,
    progress: MultiProgress,
}

impl ComputeContext {
    pub fn new(stage: &'static str, profile: Profile, seed: u64, progress: MultiProgress) -> Self {
        Self {
            stage,
            profile,
            seed,
            progress,
        }
    }

    pub fn stage(&self) -> &'static str {
        self.stage
    }
    pub fn profile(&self) -> Profile {
        self.profile
    }
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// A deterministic generator for one named use (`stream`) of the stage seed,
    /// so adding a new random use never shifts the numbers of an existing one.
    pub fn rng(&self, stream: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(stream);
        rng
    }

    /// A progress bar for a long inner loop, shown under the stage's bar.
    pub fn progress(&self, len: u64, what: &str) -> ProgressBar {
        let pb = self.progress.add(ProgressBar::new(len));
        pb.set_style(
            ProgressStyle::with_template("  {prefix:>16} {msg:<20} [{bar:30}] {pos}/{len} {eta}")
                .expect("static template")
                .progress_chars("=> "),
        );
        pb.set_prefix(self.stage);
        pb.set_message(what.to_string());
        pb
    }

    /// Runs `work` with a progress bar of `len` steps; `work` calls the tick
    /// it is given once per finished step (from any thread). For parallel
    /// loops that live outside this crate, such as `turret_sim::sweep`.
    pub fn with_progress<R>(
        &self,
        len: usize,
        what: &str,
        work: impl FnOnce(&(dyn Fn() + Sync)) -> R,
    ) -> R {
        let pb = self.progress(len as u64, what);
        let out = work(&|| pb.inc(1));
        pb.finish_and_clear();
        out
    }

    /// `f` over `items` in parallel, with a progress bar. The result is in
    /// `items` order, so every number is the same for any thread count as
    /// long as `f` depends on its item alone.
    pub fn par_map<T: Sync, R: Send>(
        &self,
        items: &[T],
        what: &str,
        f: impl Fn(&T) -> R + Sync + Send,
    ) -> Vec<R> {
        self.with_progress(items.len(), what, |tick| {
            items
                .par_iter()
                .map(|x| {
                    let y = f(x);
                    tick();
                    y
                })
                .collect()
        })
    }
}
