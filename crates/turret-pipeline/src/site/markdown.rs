//! A write-up (`paper/<stage>.md`) as HTML, rendered by pulldown-cmark.
//!
//! The parser's event stream is rewritten on the way to its HTML writer:
//!
//! - `{{stage/claim}}` placeholders become the claim's value, linked to the
//!   claim's block ([`super::claim::inline_value`]);
//! - a code span naming one of the stage's figures (`` `fig-x` ``, the
//!   project's file convention) or tables (`` `boundaries` ``) links to it,
//!   and the figure or the table's preview is shown after the top-level block
//!   that first names it;
//! - relative links and images resolve against the results dir, as they do in
//!   `REPORT.md`, which lives there: `![caption](one-drone/fig-x.svg)` shows
//!   the figure, `[t](one-drone/t.csv)` links to the table's preview;
//! - headings get ids, so the page can list its sections.
//!
//! A code span `fig-...` that names no figure of the stage, or a relative link
//! to a file the run did not write, is a problem: the site is not written.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use pulldown_cmark::{CowStr, Event, HeadingLevel, Options, Parser, Tag, TagEnd, TextMergeStream};

use crate::claims::ClaimResult;

use super::claim::inline_value;
use super::html::{page_of, slug};

/// What a write-up can refer to.
pub struct Env<'a> {
    pub stage: &'a str,
    /// The write-up's path, for messages.
    pub writeup: &'a Path,
    /// The results dir: relative links resolve against it.
    pub results: &'a Path,
    /// The stems (`fig-x`) of this stage's figures.
    pub figures: &'a BTreeSet<String>,
    /// The names of this stage's tables.
    pub tables: &'a BTreeSet<String>,
    pub claims: &'a BTreeMap<&'a str, &'a ClaimResult>,
}

/// Something the page inserts between the write-up's blocks.
#[derive(Debug, Clone, PartialEq)]
pub enum Embed {
    /// The page's own header (stage facts, recording), after the title.
    Intro,
    /// A figure of the stage, with the caption an image gave it.
    Figure { stem: String, caption: String },
    /// A table of the stage, previewed.
    Table(String),
}

/// The rendered write-up.
pub struct Rendered {
    pub html: String,
    /// Figures and tables of the stage the write-up placed.
    pub placed: Vec<Embed>,
    /// `(id, text)` of each second-level heading, for the page's contents.
    pub sections: Vec<(String, String)>,
    /// What the write-up names that this run did not write.
    pub problems: Vec<String>,
}

/// Renders `text`; `embed` turns each [`Embed`] into HTML.
pub fn render(
    text: &str,
    env: &Env,
    embed: &mut dyn FnMut(&Embed) -> anyhow::Result<String>,
) -> anyhow::Result<Rendered> {
    let mut r = Rewriter {
        env,
        out: Vec::new(),
        heading: None,
        depth: 0,
        in_link: 0,
        in_image: None,
        in_code_block: false,
        intro_done: false,
        pending: Vec::new(),
        placed: Vec::new(),
        sections: Vec::new(),
        ids: BTreeSet::new(),
        problems: Vec::new(),
    };
    let options =
        Options::ENABLE_TABLES | Options::ENABLE_FOOTNOTES | Options::ENABLE_STRIKETHROUGH;
    for event in TextMergeStream::new(Parser::new_ext(text, options)) {
        r.event(event, embed)?;
    }
    if !r.intro_done {
        r.push(Event::Html(embed(&Embed::Intro)?.into()));
    }
    let mut html = String::with_capacity(text.len() * 2);
    pulldown_cmark::html::push_html(&mut html, r.out.into_iter());
    Ok(Rendered {
        html,
        placed: r.placed,
        sections: r.sections,
        problems: r.problems,
    })
}

struct Rewriter<'e, 'a> {
    env: &'e Env<'e>,
    out: Vec<Event<'a>>,
    /// A heading being collected (its start tag and inner events), to give it an id.
    heading: Option<(HeadingLevel, Vec<Event<'a>>)>,
    depth: usize,
    in_link: usize,
    /// The caption of a figure image being read (its alt text).
    in_image: Option<(String, String)>,
    in_code_block: bool,
    intro_done: bool,
    pending: Vec<Embed>,
    placed: Vec<Embed>,
    sections: Vec<(String, String)>,
    ids: BTreeSet<String>,
    problems: Vec<String>,
}

impl<'a> Rewriter<'_, 'a> {
    fn push(&mut self, e: Event<'a>) {
        match &mut self.heading {
            Some((_, events)) => events.push(e),
            None => self.out.push(e),
        }
    }

    fn event(
        &mut self,
        event: Event<'a>,
        embed: &mut dyn FnMut(&Embed) -> anyhow::Result<String>,
    ) -> anyhow::Result<()> {
        if let Some((stem, caption)) = &mut self.in_image {
            // Inside a figure image: collect its alt text as the caption.
            match event {
                Event::End(TagEnd::Image) => {
                    let (stem, caption) = (stem.clone(), caption.trim().to_string());
                    self.in_image = None;
                    self.depth -= 1;
                    self.queue(Embed::Figure { stem, caption });
                }
                Event::Text(t) | Event::Code(t) => caption.push_str(&t),
                Event::Start(_) => self.depth += 1,
                Event::End(_) => self.depth -= 1,
                _ => {}
            }
            return Ok(());
        }
        match event {
            Event::Start(tag) => self.start(tag, embed)?,
            Event::End(end) => self.end(end, embed)?,
            Event::Text(t) => self.text(t),
            Event::Code(c) => self.code(c),
            other => self.push(other),
        }
        Ok(())
    }

    fn start(
        &mut self,
        tag: Tag<'a>,
        embed: &mut dyn FnMut(&Embed) -> anyhow::Result<String>,
    ) -> anyhow::Result<()> {
        let is_title = matches!(
            tag,
            Tag::Heading {
                level: HeadingLevel::H1,
                ..
            }
        );
        if self.depth == 0 && !self.intro_done && !is_title {
            // A write-up without a title: the page's header comes first.
            self.intro_done = true;
            self.push(Event::Html(embed(&Embed::Intro)?.into()));
        }
        self.depth += 1;
        match tag {
            Tag::Heading { level, .. } => self.heading = Some((level, Vec::new())),
            Tag::CodeBlock(kind) => {
                self.in_code_block = true;
                self.push(Event::Start(Tag::CodeBlock(kind)));
            }
            Tag::Link {
                link_type,
                dest_url,
                title,
                id,
            } => {
                self.in_link += 1;
                let dest_url = self.resolve_link(&dest_url).map_or(dest_url, CowStr::from);
                self.push(Event::Start(Tag::Link {
                    link_type,
                    dest_url,
                    title,
                    id,
                }));
            }
            Tag::Image {
                link_type,
                dest_url,
                title,
                id,
            } => match self.resolve(&dest_url) {
                Some(Target::Figure { stage, stem }) if stage == self.env.stage => {
                    self.in_image = Some((stem, String::new()));
                }
                target => {
                    let dest_url = match target {
                        Some(Target::Figure { stage, stem }) => {
                            CowStr::from(format!("fig/{stage}/{stem}.svg"))
                        }
                        Some(t) => CowStr::from(t.href()),
                        None => dest_url,
                    };
                    self.push(Event::Start(Tag::Image {
                        link_type,
                        dest_url,
                        title,
                        id,
                    }));
                }
            },
            other => self.push(Event::Start(other)),
        }
        Ok(())
    }

    fn end(
        &mut self,
        end: TagEnd,
        embed: &mut dyn FnMut(&Embed) -> anyhow::Result<String>,
    ) -> anyhow::Result<()> {
        self.depth -= 1;
        match end {
            TagEnd::Heading(level) => self.finish_heading(level),
            TagEnd::Link => {
                self.in_link -= 1;
                self.push(Event::End(end));
            }
            TagEnd::CodeBlock => {
                self.in_code_block = false;
                self.push(Event::End(end));
            }
            other => self.push(Event::End(other)),
        }
        if self.depth == 0 {
            if !self.intro_done {
                self.intro_done = true; // the title just ended
                self.push(Event::Html(embed(&Embed::Intro)?.into()));
            }
            for e in std::mem::take(&mut self.pending) {
                self.push(Event::Html(format!("{}\n", embed(&e)?).into()));
                self.placed.push(e);
            }
        }
        Ok(())
    }

    /// Emits the collected heading with an id made from its text.
    fn finish_heading(&mut self, level: HeadingLevel) {
        let Some((level_started, inner)) = self.heading.take() else {
            return;
        };
        debug_assert_eq!(level, level_started);
        let text: String = inner
            .iter()
            .filter_map(|e| match e {
                Event::Text(t) | Event::Code(t) => Some(t.as_ref()),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join(" ");
        let base = match slug(&text) {
            s if s.is_empty() => "section".to_string(),
            s => s,
        };
        let mut id = base.clone();
        let mut n = 2;
        while !self.ids.insert(id.clone()) {
            id = format!("{base}-{n}");
            n += 1;
        }
        if level == HeadingLevel::H2 {
            self.sections.push((id.clone(), text.trim().to_string()));
        }
        self.out.push(Event::Start(Tag::Heading {
            level,
            id: Some(id.into()),
            classes: Vec::new(),
            attrs: Vec::new(),
        }));
        self.out.extend(inner);
        self.out.push(Event::End(TagEnd::Heading(level)));
    }

    /// Text with its `{{stage/claim}}` placeholders filled.
    fn text(&mut self, t: CowStr<'a>) {
        if !t.contains("{{") {
            return self.push(Event::Text(t));
        }
        let mut ids = Vec::new();
        // NUL cannot occur in parsed text (the parser replaces it), so it
        // marks where each placeholder stood.
        let marked = crate::report::scan_placeholders(&t, |id| {
            ids.push(id.to_string());
            "\0".to_string()
        });
        for (i, piece) in marked.split('\0').enumerate() {
            if !piece.is_empty() {
                self.push(Event::Text(piece.to_string().into()));
            }
            if let Some(id) = ids.get(i) {
                let claim = self.env.claims.get(id.as_str()).copied();
                if self.in_code_block {
                    let shown = claim.map_or_else(
                        || format!("(claim {id} has no result in this run)"),
                        |c| format!("{} {}", c.reproduced, c.unit).trim().to_string(),
                    );
                    self.push(Event::Text(shown.into()));
                } else {
                    self.push(Event::InlineHtml(inline_value(id, claim).into()));
                }
            }
        }
    }

    /// A code span: a figure or table name links to it and places it.
    fn code(&mut self, c: CowStr<'a>) {
        let (anchor, embed) = if let Some(stem) = figure_stem(&c) {
            if !self.env.figures.contains(stem) {
                self.problems.push(format!(
                    "{} names figure `{c}`, which stage `{}` did not write (its figures: {})",
                    self.env.writeup.display(),
                    self.env.stage,
                    list(self.env.figures)
                ));
                return self.push(Event::Code(c));
            }
            (
                format!("fig-{}", slug(stem)),
                Embed::Figure {
                    stem: stem.to_string(),
                    caption: String::new(),
                },
            )
        } else if self.env.tables.contains(c.as_ref()) {
            (format!("table-{}", slug(&c)), Embed::Table(c.to_string()))
        } else {
            return self.push(Event::Code(c));
        };
        self.queue(embed);
        if self.in_link > 0 {
            return self.push(Event::Code(c));
        }
        self.push(Event::InlineHtml(
            format!("<a class=\"ref\" href=\"#{anchor}\">").into(),
        ));
        self.push(Event::Code(c));
        self.push(Event::InlineHtml("</a>".into()));
    }

    /// Shows `e` after the current top-level block, unless already placed.
    fn queue(&mut self, e: Embed) {
        let same = |x: &Embed| match (x, &e) {
            (Embed::Figure { stem: a, .. }, Embed::Figure { stem: b, .. }) => a == b,
            (a, b) => a == b,
        };
        if !self.placed.iter().any(same) && !self.pending.iter().any(same) {
            self.pending.push(e);
        }
    }

    /// A link's new destination, or `None` to keep it; a table of this stage
    /// is also placed.
    fn resolve_link(&mut self, dest: &str) -> Option<String> {
        let target = self.resolve(dest)?;
        if let Target::Table { stage, name } = &target
            && stage == self.env.stage
        {
            self.queue(Embed::Table(name.clone()));
        }
        Some(target.href())
    }

    /// What a relative link names; `None` (and a problem) when the run did
    /// not write it, `None` for an external link.
    fn resolve(&mut self, dest: &str) -> Option<Target> {
        if is_external(dest) {
            return None;
        }
        let path = dest.split('#').next().unwrap_or(dest);
        if !self.env.results.join(path).is_file() {
            self.problems.push(format!(
                "{} links to `{dest}`, which this run did not write (no {})",
                self.env.writeup.display(),
                self.env.results.join(path).display()
            ));
            return None;
        }
        Some(Target::of(path))
    }
}

/// What a link inside the results dir points at.
#[derive(Debug, PartialEq)]
enum Target {
    Figure { stage: String, stem: String },
    Table { stage: String, name: String },
    Recording { stage: String },
    File(String),
}

impl Target {
    fn of(path: &str) -> Self {
        let Some((stage, file)) = path.split_once('/').filter(|(_, f)| !f.contains('/')) else {
            return Target::File(path.to_string());
        };
        let stage = stage.to_string();
        let (stem, ext) = file.rsplit_once('.').unwrap_or((file, ""));
        match ext {
            "svg" | "png" if stem.starts_with("fig-") => Target::Figure {
                stage,
                stem: stem.to_string(),
            },
            "csv" | "parquet" => Target::Table {
                stage,
                name: stem.to_string(),
            },
            "rrd" => Target::Recording { stage },
            _ => Target::File(path.to_string()),
        }
    }

    /// The link on the site: a figure, table or recording to its place on
    /// its stage's page; another file to itself beside the site.
    fn href(&self) -> String {
        match self {
            Target::Figure { stage, stem } => format!("{}#fig-{}", page_of(stage), slug(stem)),
            Target::Table { stage, name } => format!("{}#table-{}", page_of(stage), slug(name)),
            Target::Recording { stage } => format!("{}#recording", page_of(stage)),
            Target::File(path) => format!("../{path}"),
        }
    }
}

fn is_external(dest: &str) -> bool {
    dest.contains("://")
        || dest.starts_with('#')
        || dest.starts_with("mailto:")
        || dest.starts_with('/')
}

/// `fig-x` for a code span `fig-x`, `fig-x.png` or `fig-x.svg` (lower-case
/// letters, digits and `-`: the project's figure names).
fn figure_stem(code: &str) -> Option<&str> {
    let stem = code
        .strip_suffix(".png")
        .or_else(|| code.strip_suffix(".svg"))
        .unwrap_or(code);
    let name = stem.strip_prefix("fig-")?;
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
    ok.then_some(stem)
}

fn list(names: &BTreeSet<String>) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.iter().cloned().collect::<Vec<_>>().join(", ")
    }
}
