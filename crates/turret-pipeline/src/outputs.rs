//! [`Outputs`]: where a stage's `outputs` writes its tables, figures,
//! recording and other artifacts.
//!
//! Everything lands in the stage's temporary directory; the runner renames it
//! into `results/<stage>/` only after the stage succeeded and every declared
//! claim was reported.

use std::path::{Path, PathBuf};

use anyhow::Context;
use polars::prelude::DataFrame;

use crate::config::Profile;
use crate::figure::{self, Figure};
use crate::tables;

/// The application id of every recording this project writes.
pub const APPLICATION_ID: &str = "turret-repro";

pub struct Outputs {
    stage: &'static str,
    title: &'static str,
    profile: Profile,
    seed: u64,
    dir: PathBuf,
    recording: Option<rerun::RecordingStream>,
    recording_id: Option<String>,
    files: Vec<String>,
}

impl Outputs {
    pub fn new(
        stage: &'static str,
        title: &'static str,
        profile: Profile,
        seed: u64,
        dir: PathBuf,
    ) -> Self {
        Self {
            stage,
            title,
            profile,
            seed,
            dir,
            recording: None,
            recording_id: None,
            files: Vec::new(),
        }
    }

    /// Names the recording after the stage and its params hash, so two runs
    /// of the same inputs write a recording with the same id (the SDK would
    /// otherwise draw a random one); call before the first [`Self::recording`].
    pub fn identify(&mut self, params_hash: &str) {
        let short = &params_hash[..params_hash.len().min(16)];
        self.recording_id = Some(format!("{}-{short}", self.stage));
    }

    /// The temporary output directory (becomes `results/<stage>/`).
    pub fn dir(&self) -> &Path {
        &self.dir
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
            let mut builder =
                rerun::RecordingStreamBuilder::new(APPLICATION_ID).recording_name(self.stage);
            if let Some(id) = &self.recording_id {
                // An explicit id turns the properties (name, start time) off; keep them.
                builder = builder.recording_id(id.clone()).send_properties(true);
            }
            let rec = builder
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

    /// Flushes the recording and hands back the files written, sorted.
    pub fn finish(mut self) -> anyhow::Result<Vec<String>> {
        if self.recording.is_none() {
            self.recording()?; // every stage leaves a recording, if only its description
        }
        if let Some(rec) = self.recording.take() {
            rec.flush_blocking().context("flushing the recording")?;
        }
        self.files.sort();
        self.files.dedup();
        Ok(self.files)
    }
}
