//! [`StageContext`]: what a running stage writes to and reports into.
//!
//! Everything lands in the stage's temporary directory; the runner renames it
//! into `results/<stage>/` only after the stage succeeded and every declared
//! claim was reported.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Context;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use polars::prelude::DataFrame;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::claims::Reproduced;
use crate::config::Profile;
use crate::figure::{self, Figure};
use crate::tables;

/// The application id of every recording this project writes.
pub const APPLICATION_ID: &str = "turret-repro";

pub struct StageContext {
    stage: &'static str,
    title: &'static str,
    profile: Profile,
    seed: u64,
    dir: PathBuf,
    progress: MultiProgress,
    recording: Option<rerun::RecordingStream>,
    reports: BTreeMap<String, Reproduced>,
    files: Vec<String>,
}

impl StageContext {
    pub fn new(
        stage: &'static str,
        title: &'static str,
        profile: Profile,
        seed: u64,
        dir: PathBuf,
        progress: MultiProgress,
    ) -> Self {
        Self {
            stage,
            title,
            profile,
            seed,
            dir,
            progress,
            recording: None,
            reports: BTreeMap::new(),
            files: Vec::new(),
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
    /// The temporary output directory (becomes `results/<stage>/`).
    pub fn out_dir(&self) -> &Path {
        &self.dir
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

    /// Writes `<name>.parquet` and `<name>.csv`.
    pub fn write_table(&mut self, name: &str, df: &mut DataFrame) -> anyhow::Result<()> {
        tables::write_table(&self.dir, name, df)?;
        self.files.push(format!("{name}.parquet"));
        self.files.push(format!("{name}.csv"));
        Ok(())
    }

    /// Draws `<name>.png` and `<name>.svg` (name should start with `fig-`).
    pub fn figure<F: Figure>(
        &mut self,
        name: &str,
        size: (u32, u32),
        fig: &F,
    ) -> anyhow::Result<()> {
        figure::render(&self.dir, name, size, fig)?;
        self.files.push(format!("{name}.png"));
        self.files.push(format!("{name}.svg"));
        Ok(())
    }

    /// The stage's rerun recording, saved to `<stage>.rrd`.
    pub fn recording(&mut self) -> anyhow::Result<&rerun::RecordingStream> {
        if self.recording.is_none() {
            let path = self.dir.join(format!("{}.rrd", self.stage));
            let rec = rerun::RecordingStreamBuilder::new(APPLICATION_ID)
                .recording_name(self.stage)
                .save(&path)
                .with_context(|| format!("creating recording {}", path.display()))?;
            rec.log_static(
                "about",
                &rerun::TextDocument::from_markdown(format!(
                    "# {}\n\n{}\n\nProfile `{}`, seed {}. See `paper/{}.md` and `results/REPORT.md`.",
                    self.stage,
                    self.title,
                    self.profile.as_str(),
                    self.seed,
                    self.stage
                )),
            )?;
            self.files.push(format!("{}.rrd", self.stage));
            self.recording = Some(rec);
        }
        Ok(self.recording.as_ref().expect("just created"))
    }

    /// Sets the viewer layout: `root` is usually a `Grid` or `Tabs` of one
    /// view per paper figure (see `rerun::blueprint`), so the recording opens
    /// to views a reader recognises instead of the viewer's guesses.
    pub fn blueprint(
        &mut self,
        root: impl Into<rerun::blueprint::ContainerLike>,
    ) -> anyhow::Result<()> {
        let bp = rerun::blueprint::Blueprint::new(root);
        bp.send(
            self.recording()?,
            rerun::blueprint::BlueprintActivation::default(),
        )
        .context("sending the blueprint")?;
        Ok(())
    }

    /// A path for another artifact (an MCAP log, say) in the output dir.
    pub fn artifact_path(&mut self, file_name: &str) -> PathBuf {
        self.files.push(file_name.to_string());
        self.dir.join(file_name)
    }

    /// Reports the reproduced value of claim `id` (the short id of the TOML).
    pub fn report(&mut self, id: &str, value: Reproduced) {
        self.reports.insert(id.to_string(), value);
    }

    /// Flushes the recording and hands back what the stage reported and wrote.
    pub fn finish(mut self) -> anyhow::Result<(BTreeMap<String, Reproduced>, Vec<String>)> {
        if self.recording.is_none() {
            self.recording()?; // every stage leaves a recording, if only its description
        }
        if let Some(rec) = self.recording.take() {
            rec.flush_blocking().context("flushing the recording")?;
        }
        self.files.sort();
        self.files.dedup();
        Ok((self.reports, self.files))
    }
}
