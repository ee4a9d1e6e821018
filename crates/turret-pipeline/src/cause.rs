//! Causes that explain themselves from the run: the placeholder language of
//! a deviation's `cause`, its filling from a run's tables, the rule on digits
//! typed by hand, and the `evidence` references.
//!
//! A cause is prose with `{{...}}` placeholders. Each placeholder is a verb
//! and its arguments, separated by spaces (double quotes keep a value with
//! spaces together):
//!
//! | placeholder | fills in |
//! |---|---|
//! | `{{value}}` | this claim's reproduced value |
//! | `{{value CLAIM}}` | another claim's reproduced value (`stage/id`, or `id` in this stage) |
//! | `{{reproduced}}`, `{{reproduced CLAIM}}` | the ledger's display string of a claim |
//! | `{{param NAME}}` | a parameter of this claim's stage in this run's profile (`a.b`, `list[1]`) |
//! | `{{cell TABLE COLUMN FILTER...}}` | the one cell of COLUMN in the row the filters select |
//! | `{{min\|max\|mean\|median\|sum TABLE COLUMN FILTER...}}` | that statistic of COLUMN over the selected rows |
//! | `{{count TABLE FILTER...}}` | how many rows the filters select |
//!
//! TABLE is `stage/table` (the run's `results/<stage>/<table>.parquet`), a
//! bare `table` of this claim's stage, `claims` (the ledger) or `readings`.
//! A FILTER is `column=value`, or with `!=`, `<`, `<=`, `>`, `>=`; numbers
//! compare as numbers (to 1e-9 relative), text exactly, an empty cell as `""`;
//! a value `$NAME` is that parameter of the claim's stage (`n>=$fit_min_n`).
//! Trailing modifiers format a number: `.N` (N decimals), `%` (times 100),
//! `abs`. Numbers otherwise show three significant digits (whole numbers
//! whole); parameters show as declared.
//!
//! **Digits typed by hand.** Outside placeholders a cause may carry digits
//! only in names (a token that starts with a letter: `alpha1`, `pi/2`,
//! `fig9-joint-share`, `III-B`; `2D`/`3D`; a multiple of pi written as one
//! token, `2pi`, `3pi/2`) and in references (after `Sec.`,
//! `Fig.`, `Figs.`, `eq.`, `eqs.`, `Table`, ...: `Fig. 9a`, `eqs. (2)-(3)`)
//! and in the paper's labels of its two drones (`drone 1`, `drone 2's`).
//! Any other number is a result, or a parameter, typed by hand: check fails
//! on it, naming the claim. A parameter goes through `{{param NAME}}`, so
//! the cause shows the value this profile ran with.
//!
//! **Evidence** is a list of `TABLE:COLUMN` (the column must exist in this
//! run) and `readings:CLAIM` (the claim must have rows in `readings`).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::PathBuf;

use polars::prelude::{DataFrame, DataType};

use crate::claims::{ClaimResult, decimals_for};

/// A parsed placeholder.
#[derive(Debug, Clone, PartialEq)]
pub struct Placeholder {
    pub verb: Verb,
    /// The claim of `value`/`reproduced`; the table of the others.
    pub target: Option<String>,
    pub column: Option<String>,
    pub filters: Vec<Filter>,
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verb {
    Value,
    Reproduced,
    Param,
    Cell,
    Min,
    Max,
    Mean,
    Median,
    Sum,
    Count,
}

impl Verb {
    fn parse(s: &str) -> Option<Verb> {
        Some(match s {
            "value" => Verb::Value,
            "reproduced" => Verb::Reproduced,
            "param" => Verb::Param,
            "cell" => Verb::Cell,
            "min" => Verb::Min,
            "max" => Verb::Max,
            "mean" => Verb::Mean,
            "median" => Verb::Median,
            "sum" => Verb::Sum,
            "count" => Verb::Count,
            _ => return None,
        })
    }
    fn is_statistic(self) -> bool {
        matches!(
            self,
            Verb::Min | Verb::Max | Verb::Mean | Verb::Median | Verb::Sum
        )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Filter {
    pub column: String,
    pub op: Op,
    pub value: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// How a number is shown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Format {
    pub decimals: Option<usize>,
    pub percent: bool,
    pub abs: bool,
}

/// One piece of a cause: literal text or a placeholder.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    Text(String),
    Slot(Placeholder),
}

/// Splits a cause into text and placeholders; a malformed placeholder is an
/// error (bad input, reported with the TOML field by [`crate::config`]).
pub fn parse(template: &str) -> Result<Vec<Piece>, String> {
    let mut pieces = Vec::new();
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        if start > 0 {
            pieces.push(Piece::Text(rest[..start].to_string()));
        }
        let after = &rest[start + 2..];
        let end = after
            .find("}}")
            .ok_or_else(|| format!("unclosed placeholder `{{{{{}`", short(after)))?;
        pieces.push(Piece::Slot(parse_placeholder(&after[..end])?));
        rest = &after[end + 2..];
    }
    if rest.contains("}}") {
        return Err("`}}` without an opening `{{`".into());
    }
    if !rest.is_empty() {
        pieces.push(Piece::Text(rest.to_string()));
    }
    Ok(pieces)
}

fn short(s: &str) -> String {
    s.chars().take(30).collect()
}

fn parse_placeholder(inner: &str) -> Result<Placeholder, String> {
    let tokens = tokenize(inner)?;
    let bad = |why: &str| format!("placeholder `{{{{{}}}}}`: {why}", inner.trim());
    let (verb_s, args) = tokens.split_first().ok_or_else(|| bad("empty"))?;
    let verb = Verb::parse(verb_s).ok_or_else(|| {
        bad("unknown verb (expected value, reproduced, param, cell, min, max, mean, median, sum or count)")
    })?;
    let mut format = Format::default();
    let mut positional = Vec::new();
    let mut filters = Vec::new();
    for t in args {
        if let Some(n) = t.strip_prefix('.').filter(|n| !n.is_empty()) {
            format.decimals = Some(n.parse().map_err(|_| bad("`.N` needs a whole N"))?);
        } else if t == "%" {
            format.percent = true;
        } else if t == "abs" {
            format.abs = true;
        } else if let Some(f) = parse_filter(t) {
            filters.push(f);
        } else {
            positional.push(t.clone());
        }
    }
    let (want, takes_filters) = match verb {
        Verb::Value | Verb::Reproduced => (0..=1, false),
        Verb::Param => (1..=1, false),
        Verb::Cell => (2..=2, true),
        v if v.is_statistic() => (2..=2, true),
        _ => (1..=1, true), // count
    };
    if !want.contains(&positional.len()) {
        return Err(bad(match verb {
            Verb::Value | Verb::Reproduced => "takes at most a claim id",
            Verb::Param => "takes one parameter name",
            Verb::Count => "takes a table, then filters",
            _ => "takes a table and a column, then filters",
        }));
    }
    if !takes_filters && !filters.is_empty() {
        return Err(bad("takes no filters"));
    }
    let mut positional = positional.into_iter();
    Ok(Placeholder {
        verb,
        target: positional.next(),
        column: positional.next(),
        filters,
        format,
    })
}

/// Splits on whitespace; a double-quoted stretch stays one token (quotes dropped).
fn tokenize(s: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut started = false;
    for ch in s.chars() {
        match ch {
            '"' => {
                quoted = !quoted;
                started = true;
            }
            c if c.is_whitespace() && !quoted => {
                if started {
                    out.push(std::mem::take(&mut cur));
                    started = false;
                }
            }
            c => {
                cur.push(c);
                started = true;
            }
        }
    }
    if quoted {
        return Err(format!("unbalanced `\"` in `{{{{{}}}}}`", s.trim()));
    }
    if started {
        out.push(cur);
    }
    Ok(out)
}

fn parse_filter(t: &str) -> Option<Filter> {
    let at = t.find(['=', '<', '>', '!'])?;
    let (column, rest) = t.split_at(at);
    let (op, value) = [
        ("<=", Op::Le),
        (">=", Op::Ge),
        ("!=", Op::Ne),
        ("=", Op::Eq),
        ("<", Op::Lt),
        (">", Op::Gt),
    ]
    .into_iter()
    .find_map(|(s, op)| rest.strip_prefix(s).map(|v| (op, v)))?;
    (!column.is_empty()).then(|| Filter {
        column: column.to_string(),
        op,
        value: value.to_string(),
    })
}

/// Where placeholders find their data: the run's tables and parameters.
pub trait Sources {
    /// `stage/table`, `claims` or `readings`.
    fn table(&self, name: &str) -> Result<DataFrame, String>;
    /// The params a stage ran with (its manifest's `params`).
    fn params(&self, stage: &str) -> Result<serde_json::Value, String>;
}

/// The sources of a results dir: stage tables and manifests read from disk
/// (each once), the ledger's own two tables given.
pub struct RunSources {
    out: PathBuf,
    claims: DataFrame,
    readings: DataFrame,
    tables: RefCell<BTreeMap<String, Result<DataFrame, String>>>,
}

impl RunSources {
    pub fn new(out: PathBuf, claims: DataFrame, readings: DataFrame) -> Self {
        RunSources {
            out,
            claims,
            readings,
            tables: RefCell::new(BTreeMap::new()),
        }
    }
}

impl Sources for RunSources {
    fn table(&self, name: &str) -> Result<DataFrame, String> {
        match name {
            "claims" => return Ok(self.claims.clone()),
            "readings" => return Ok(self.readings.clone()),
            _ => {}
        }
        let (stage, table) = name
            .split_once('/')
            .ok_or_else(|| format!("table `{name}` names no stage"))?;
        let path = self.out.join(stage).join(format!("{table}.parquet"));
        self.tables
            .borrow_mut()
            .entry(name.to_string())
            .or_insert_with(|| {
                // The path relative to the results dir: the message lands in
                // the ledger, which must not depend on where the run wrote it.
                crate::tables::read_parquet(&path).map_err(|_| {
                    format!("no table `{name}` in this run ({stage}/{table}.parquet is missing)")
                })
            })
            .clone()
    }

    fn params(&self, stage: &str) -> Result<serde_json::Value, String> {
        crate::manifest::Manifest::read(&self.out.join(stage))
            .map(|m| m.params)
            .map_err(|_| format!("stage `{stage}` has no manifest in this run"))
    }
}

/// `name` as `stage/name` when it names no stage (`claims` and `readings` stay).
fn qualify(stage: &str, name: &str) -> String {
    if name.contains('/') || name == "claims" || name == "readings" {
        name.to_string()
    } else {
        format!("{stage}/{name}")
    }
}

/// Whose text a placeholder fills: a stage, and the claim whose cause it is
/// (none in a write-up, which names the claim it quotes).
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    pub stage: &'a str,
    pub claim: Option<&'a ClaimResult>,
}

impl<'a> Context<'a> {
    /// The context of `claim`'s own cause.
    pub fn of(claim: &'a ClaimResult) -> Self {
        Context {
            stage: &claim.stage,
            claim: Some(claim),
        }
    }

    fn claim(&self) -> Result<&'a ClaimResult, String> {
        self.claim
            .ok_or_else(|| "outside a cause there is no claim of its own: name one".to_string())
    }
}

/// Fills `this` row's cause template; every placeholder that does not
/// resolve is one error, naming the placeholder and why.
pub fn fill(template: &str, this: &ClaimResult, src: &dyn Sources) -> Result<String, Vec<String>> {
    let pieces = parse(template).map_err(|e| vec![e])?;
    let mut out = String::new();
    let mut errors = Vec::new();
    for p in pieces {
        match p {
            Piece::Text(t) => out.push_str(&t),
            Piece::Slot(ph) => match resolve(&ph, Context::of(this), src) {
                Ok(s) => out.push_str(&s),
                Err(e) => errors.push(format!("{}: {e}", show(&ph))),
            },
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// Whether a placeholder's inside starts with a verb of this language.
pub fn is_data(inner: &str) -> bool {
    inner
        .split_whitespace()
        .next()
        .is_some_and(|verb| Verb::parse(verb).is_some())
}

/// The text of one placeholder's inside (`cell TABLE COLUMN ...`) in
/// `ctx`; `None` when it does not start with a verb of this language (a
/// write-up's `{{stage/id}}` claim reference, say).
pub fn fill_one(inner: &str, ctx: Context, src: &dyn Sources) -> Option<Result<String, String>> {
    if !is_data(inner) {
        return None;
    }
    Some(
        parse_placeholder(inner)
            .and_then(|ph| resolve(&ph, ctx, src).map_err(|e| format!("{}: {e}", show(&ph)))),
    )
}

fn show(ph: &Placeholder) -> String {
    let verb = format!("{:?}", ph.verb).to_lowercase();
    let mut parts = vec![verb];
    parts.extend(ph.target.clone());
    parts.extend(ph.column.clone());
    format!("{{{{{}}}}}", parts.join(" "))
}

fn resolve(ph: &Placeholder, ctx: Context, src: &dyn Sources) -> Result<String, String> {
    match ph.verb {
        Verb::Value => match &ph.target {
            None => {
                let this = ctx.claim()?;
                let x = this
                    .reproduced_value
                    .ok_or("this claim carries no typed value")?;
                let f = match (ph.format.decimals, this.tolerance) {
                    (None, Some(t)) => Format {
                        decimals: Some(decimals_for(Some(t))),
                        ..ph.format
                    },
                    _ => ph.format,
                };
                Ok(number(x, f))
            }
            Some(id) => {
                let id = qualify(ctx.stage, id);
                claim_cell(src, &id, "reproduced_value").and_then(|v| v.show(ph.format))
            }
        },
        Verb::Reproduced => match &ph.target {
            None => Ok(ctx.claim()?.reproduced.clone()),
            Some(id) => claim_cell(src, &qualify(ctx.stage, id), "reproduced")
                .and_then(|v| v.show(ph.format)),
        },
        Verb::Param => {
            let name = ph.target.as_deref().unwrap_or_default();
            let params = src.params(ctx.stage)?;
            let v = param_at(&params, name)
                .ok_or_else(|| format!("stage `{}` has no parameter `{name}`", ctx.stage))?;
            Ok(show_json(v, ph.format))
        }
        Verb::Cell
        | Verb::Count
        | Verb::Min
        | Verb::Max
        | Verb::Mean
        | Verb::Median
        | Verb::Sum => {
            let table = qualify(ctx.stage, ph.target.as_deref().unwrap_or_default());
            let df = src.table(&table)?;
            let filters = with_params(&ph.filters, ctx.stage, src)?;
            let rows = select(&df, &table, &filters)?;
            if ph.verb == Verb::Count {
                return Ok(rows.len().to_string());
            }
            let column = ph.column.as_deref().unwrap_or_default();
            let values = column_values(&df, &table, column)?;
            let picked: Vec<&Val> = rows.iter().map(|&i| &values[i]).collect();
            if ph.verb == Verb::Cell {
                return match picked.as_slice() {
                    [one] => one.show(ph.format),
                    [] => Err(format!("no row of `{table}` matches the filters")),
                    many => Err(format!(
                        "{} rows of `{table}` match the filters; a cell needs exactly one",
                        many.len()
                    )),
                };
            }
            let mut xs = picked
                .iter()
                .filter(|v| !matches!(v, Val::Null))
                .map(|v| match v {
                    Val::Num(x) => Ok(*x),
                    _ => Err(format!("column `{column}` of `{table}` is not numeric")),
                })
                .collect::<Result<Vec<f64>, String>>()?;
            if xs.is_empty() {
                return Err(format!(
                    "no row of `{table}` with a `{column}` matches the filters"
                ));
            }
            xs.sort_by(f64::total_cmp);
            let n = xs.len();
            let x = match ph.verb {
                Verb::Min => xs[0],
                Verb::Max => xs[n - 1],
                Verb::Mean => xs.iter().sum::<f64>() / n as f64,
                Verb::Sum => xs.iter().sum::<f64>(),
                _ if n % 2 == 1 => xs[n / 2],
                _ => 0.5 * (xs[n / 2 - 1] + xs[n / 2]),
            };
            Ok(number(x, ph.format))
        }
    }
}

/// The filters with each `$NAME` value replaced by that parameter of
/// `stage`, so a filter follows the declared threshold.
fn with_params(filters: &[Filter], stage: &str, src: &dyn Sources) -> Result<Vec<Filter>, String> {
    filters
        .iter()
        .map(|f| match f.value.strip_prefix('$') {
            None => Ok(f.clone()),
            Some(name) => {
                let params = src.params(stage)?;
                let v = param_at(&params, name)
                    .ok_or_else(|| format!("stage `{stage}` has no parameter `{name}`"))?;
                Ok(Filter {
                    value: show_json(v, Format::default()),
                    ..f.clone()
                })
            }
        })
        .collect()
}

fn claim_cell(src: &dyn Sources, id: &str, column: &str) -> Result<Val, String> {
    let df = src.table("claims")?;
    let rows = select(
        &df,
        "claims",
        &[Filter {
            column: "claim_id".into(),
            op: Op::Eq,
            value: id.to_string(),
        }],
    )?;
    let [row] = rows.as_slice() else {
        return Err(format!("no claim `{id}` in the ledger"));
    };
    let v = column_values(&df, "claims", column)?.swap_remove(*row);
    match v {
        Val::Null => Err(format!("claim `{id}` carries no typed value")),
        v => Ok(v),
    }
}

/// A cell, typed as the placeholder language sees it.
#[derive(Debug, Clone, PartialEq)]
enum Val {
    Num(f64),
    Text(String),
    Bool(bool),
    Null,
}

impl Val {
    fn show(&self, f: Format) -> Result<String, String> {
        match self {
            Val::Num(x) => Ok(number(*x, f)),
            Val::Text(s) => Ok(s.clone()),
            Val::Bool(b) => Ok(b.to_string()),
            Val::Null => Err("the cell is empty".into()),
        }
    }

    fn matches(&self, op: Op, want: &str) -> bool {
        use std::cmp::Ordering::*;
        let ord = match (self, want.parse::<f64>()) {
            (Val::Num(x), Ok(w)) => {
                if (x - w).abs() <= 1e-9 * w.abs().max(1.0) {
                    Equal
                } else {
                    x.total_cmp(&w)
                }
            }
            (Val::Text(s), _) => s.as_str().cmp(want),
            (Val::Bool(b), _) => b.to_string().as_str().cmp(want),
            (Val::Null, _) => "".cmp(want),
            (Val::Num(_), Err(_)) => return op == Op::Ne,
        };
        match op {
            Op::Eq => ord == Equal,
            Op::Ne => ord != Equal,
            Op::Lt => ord == Less,
            Op::Le => ord != Greater,
            Op::Gt => ord == Greater,
            Op::Ge => ord != Less,
        }
    }
}

fn column_values(df: &DataFrame, table: &str, column: &str) -> Result<Vec<Val>, String> {
    let col = df
        .column(column)
        .map_err(|_| format!("table `{table}` has no column `{column}`"))?;
    let s = col.as_materialized_series();
    let dt = s.dtype();
    let err = |e: polars::error::PolarsError| format!("column `{column}` of `{table}`: {e}");
    Ok(if dt.is_bool() {
        let ca = s.bool().map_err(err)?;
        (0..ca.len())
            .map(|i| ca.get(i).map_or(Val::Null, Val::Bool))
            .collect()
    } else if dt.is_primitive_numeric() {
        let f = s.cast(&DataType::Float64).map_err(err)?;
        let ca = f.f64().map_err(err)?;
        (0..ca.len())
            .map(|i| ca.get(i).map_or(Val::Null, Val::Num))
            .collect()
    } else {
        let t = s.cast(&DataType::String).map_err(err)?;
        let ca = t.str().map_err(err)?;
        (0..ca.len())
            .map(|i| ca.get(i).map_or(Val::Null, |s| Val::Text(s.to_string())))
            .collect()
    })
}

/// The rows of `df` that every filter selects.
fn select(df: &DataFrame, table: &str, filters: &[Filter]) -> Result<Vec<usize>, String> {
    let mut rows: Vec<usize> = (0..df.height()).collect();
    for f in filters {
        let values = column_values(df, table, &f.column)?;
        rows.retain(|&i| values[i].matches(f.op, &f.value));
    }
    Ok(rows)
}

/// `a.b[2]` in a JSON object.
fn param_at<'a>(v: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    let mut cur = v;
    for part in path.split('.') {
        let (key, indices) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            cur = cur.get(key)?;
        }
        for idx in indices.split('[').filter(|s| !s.is_empty()) {
            cur = cur.get(idx.strip_suffix(']')?.parse::<usize>().ok()?)?;
        }
    }
    Some(cur)
}

fn show_json(v: &serde_json::Value, f: Format) -> String {
    match v {
        serde_json::Value::Number(n) => match (n.as_f64(), f == Format::default()) {
            (Some(x), false) => number(x, f),
            _ => n.to_string(),
        },
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Array(a) => a
            .iter()
            .map(|x| show_json(x, f))
            .collect::<Vec<_>>()
            .join(", "),
        other => other.to_string(),
    }
}

/// A number as a cause shows it: `f`'s decimals, or three significant
/// digits with trailing zeros dropped (a whole number whole, one below 1e-4
/// in exponent form).
pub fn number(x: f64, f: Format) -> String {
    let mut x = if f.percent { 100.0 * x } else { x };
    if f.abs {
        x = x.abs();
    }
    if let Some(d) = f.decimals {
        return format!("{x:.d$}");
    }
    if !x.is_finite() {
        return x.to_string();
    }
    if x.fract() == 0.0 && x.abs() < 1e15 {
        return format!("{x:.0}");
    }
    if x.abs() < 1e-4 {
        // 8.88e-16, 2e-6: a tiny number in the exponent form it is read in.
        let s = format!("{x:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    let d = (2 - magnitude).max(0) as usize;
    let s = format!("{x:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Words after which a number is a reference or a label, not a result.
const REFERENCE_WORDS: [&str; 14] = [
    "sec", "section", "sections", "fig", "figs", "figure", "figures", "eq", "eqs", "equation",
    "table", "appendix", "drone", "drones",
];

/// The numbers typed by hand in a cause (outside placeholders), other than
/// those in names and references (see the module doc).
pub fn hand_typed_numbers(template: &str) -> Vec<String> {
    let text: String = match parse(template) {
        Ok(pieces) => pieces
            .iter()
            .map(|p| match p {
                Piece::Text(t) => t.as_str(),
                Piece::Slot(_) => " ",
            })
            .collect(),
        Err(_) => return Vec::new(), // syntax is reported on its own
    };
    let is_tok = |c: char| c.is_ascii_alphanumeric() || "_./-+'".contains(c);
    let tokens: Vec<&str> = text
        .split(|c: char| !is_tok(c))
        .map(|t| {
            t.strip_suffix("'s")
                .unwrap_or(t)
                .trim_end_matches(['.', '\''])
        })
        .filter(|t| !t.is_empty())
        .collect();
    let is_number = |t: &str| {
        let body = t.trim_start_matches(['-', '+', '.']);
        body.starts_with(|c: char| c.is_ascii_digit()) && !is_dimension(body)
    };
    // A number is a reference when it follows a reference word, or follows
    // `-`/`and`/`or`/`to` after a reference number ("Figs. 7 and 8").
    let joiner = |t: &str| matches!(t, "-" | "and" | "or" | "to");
    let mut found = Vec::new();
    let mut reference = vec![false; tokens.len()];
    for (i, t) in tokens.iter().enumerate() {
        if !is_number(t) {
            continue;
        }
        let after_word =
            i > 0 && REFERENCE_WORDS.contains(&tokens[i - 1].to_ascii_lowercase().as_str());
        let after_joined = i > 1 && joiner(tokens[i - 1]) && reference[i - 2];
        reference[i] = after_word || after_joined;
        if !reference[i] {
            found.push(t.to_string());
        }
    }
    found
}

/// `2D`, `3D` (a dimension) and `2pi`, `3pi/2` (a multiple of pi, as the
/// paper writes its formulas): names, not results.
fn is_dimension(t: &str) -> bool {
    let digits = t.trim_start_matches(|c: char| c.is_ascii_digit());
    (t.len() == 2 && t.ends_with('D') && digits.len() == 1) || digits.starts_with("pi")
}

/// A parsed evidence item.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Evidence {
    /// A column of a table.
    Column { table: String, column: String },
    /// A claim's rows in the readings table.
    Readings { claim: String },
}

/// Parses `TABLE:COLUMN` or `readings:CLAIM` (syntax only).
pub fn parse_evidence(item: &str) -> Result<Evidence, String> {
    let (left, right) = item
        .split_once(':')
        .filter(|(l, r)| !l.trim().is_empty() && !r.trim().is_empty())
        .ok_or_else(|| {
            format!("evidence `{item}` must be `TABLE:COLUMN` or `readings:STAGE/CLAIM`")
        })?;
    let (left, right) = (left.trim().to_string(), right.trim().to_string());
    Ok(if left == "readings" && right.contains('/') {
        Evidence::Readings { claim: right }
    } else {
        Evidence::Column {
            table: left,
            column: right,
        }
    })
}

impl Evidence {
    /// The item with bare names qualified by `stage`.
    pub fn qualified(&self, stage: &str) -> String {
        match self {
            Evidence::Column { table, column } => format!("{}:{column}", qualify(stage, table)),
            Evidence::Readings { claim } => format!("readings:{}", qualify(stage, claim)),
        }
    }

    /// Does this run hold the evidence?
    pub fn check(&self, stage: &str, src: &dyn Sources) -> Result<(), String> {
        match self {
            Evidence::Column { table, column } => {
                let t = qualify(stage, table);
                let df = src.table(&t)?;
                column_values(&df, &t, column).map(|_| ())
            }
            Evidence::Readings { claim } => {
                let id = qualify(stage, claim);
                let df = src.table("readings")?;
                let rows = select(
                    &df,
                    "readings",
                    &[Filter {
                        column: "claim_id".into(),
                        op: Op::Eq,
                        value: id.clone(),
                    }],
                )?;
                if rows.is_empty() {
                    Err(format!("claim `{id}` has no rows in readings"))
                } else {
                    Ok(())
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{Kind, PublishedSource, Status};
    use polars::prelude::*;

    struct Fixed {
        tables: BTreeMap<String, DataFrame>,
        params: serde_json::Value,
    }

    impl Sources for Fixed {
        fn table(&self, name: &str) -> Result<DataFrame, String> {
            self.tables
                .get(name)
                .cloned()
                .ok_or_else(|| format!("no table `{name}` in this run"))
        }
        fn params(&self, _stage: &str) -> Result<serde_json::Value, String> {
            Ok(self.params.clone())
        }
    }

    fn row(id: &str, value: Option<f64>) -> ClaimResult {
        ClaimResult {
            claim_id: format!("st/{id}"),
            stage: "st".into(),
            statement: "s".into(),
            published: "p".into(),
            reproduced: "shown 1.25".into(),
            published_value: None,
            reproduced_value: value,
            unit: String::new(),
            tolerance: Some(0.05),
            status: Status::Deviates,
            reading: String::new(),
            readings: Vec::new(),
            paper_ref: "II".into(),
            kind: Kind::PaperValue,
            published_source: PublishedSource::Paper,
            class: None,
            cause_template: String::new(),
            cause: String::new(),
            evidence: Vec::new(),
        }
    }

    fn sources() -> Fixed {
        let claims = df!(
            "claim_id" => ["st/a", "other/b"],
            "reproduced" => ["1.25", "fails"],
            "reproduced_value" => [Some(1.25), None],
        )
        .unwrap();
        let readings = df!(
            "claim_id" => ["st/a", "st/a"],
            "reading" => ["literal: x", "chosen y"],
            "reproduced_value" => [0.5, 1.25],
        )
        .unwrap();
        let dist = df!(
            "formation" => ["plane", "plane", "cylinder", "cylinder"],
            "xi" => [0.0, 0.4000000000000001, 0.0, 0.4],
            "max_distance_m" => [Some(15.0), Some(16.5), Some(45.0), None],
            "hurt" => [true, false, true, true],
            "note" => [None, Some("pocket"), None, None],
        )
        .unwrap();
        Fixed {
            tables: BTreeMap::from([
                ("claims".to_string(), claims),
                ("readings".to_string(), readings),
                ("st/dist".to_string(), dist),
            ]),
            params: serde_json::json!({ "step": 0.5, "grid": { "xi": [0.1, 0.3] }, "rule": "range" }),
        }
    }

    fn filled(t: &str) -> Result<String, Vec<String>> {
        fill(t, &row("a", Some(1.234)), &sources())
    }

    #[test]
    fn every_verb_fills_from_the_run() {
        let errs = filled("{{count dist xi<$nope}}").unwrap_err();
        assert!(errs[0].contains("no parameter `nope`"), "{errs:?}");
        let s = filled(
            "v {{value}} / {{value a}} / {{value st/a .1}}; shown {{reproduced}}; \
             step {{param step}}, xi {{param grid.xi[1]}} of [{{param grid.xi}}], rule {{param rule}}; \
             plane at xi 0.4: {{cell dist max_distance_m formation=plane xi=0.4}} m; \
             {{count dist hurt=true}} hurt, {{count st/dist note=\"\"}} without a note; \
             {{min dist max_distance_m}}..{{max dist max_distance_m xi<0.2}}, \
             mean {{mean dist max_distance_m formation=plane}}, median {{median dist max_distance_m}}, \
             sum {{sum dist max_distance_m}}; \
             literal {{cell readings reproduced_value claim_id=st/a \"reading=literal: x\"}}; \
             {{cell dist note formation=plane xi>0}}; {{value a % .0}} %; {{cell dist xi formation=cylinder xi>0 abs .2}}; \
             {{count dist xi>=$grid.xi[1]}} at or above the declared xi",
        )
        .unwrap();
        assert_eq!(
            s,
            "v 1.234 / 1.25 / 1.2; shown shown 1.25; step 0.5, xi 0.3 of [0.1, 0.3], rule range; \
             plane at xi 0.4: 16.5 m; 3 hurt, 3 without a note; 15..45, mean 15.8, median 16.5, sum 76.5; \
             literal 0.5; pocket; 125 %; 0.40; 2 at or above the declared xi"
        );
    }

    #[test]
    fn each_unresolvable_placeholder_is_one_error() {
        let errs = filled(
            "{{cell dist nope formation=plane xi=0}} {{cell nope x}} {{cell dist max_distance_m formation=plane}} \
             {{value other/b}} {{param nope}} {{cell dist max_distance_m formation=cylinder xi=0.4}} \
             {{value nope/x}} {{max dist note}} ok",
        )
        .unwrap_err();
        assert_eq!(errs.len(), 8, "{errs:?}");
        assert!(errs[0].contains("no column `nope`"), "{errs:?}");
        assert!(errs[1].contains("no table `st/nope`"), "{errs:?}");
        assert!(errs[2].contains("2 rows"), "{errs:?}");
        assert!(errs[3].contains("no typed value"), "{errs:?}");
        assert!(errs[4].contains("no parameter `nope`"), "{errs:?}");
        assert!(errs[5].contains("empty"), "{errs:?}");
        assert!(errs[6].contains("no claim `nope/x`"), "{errs:?}");
        assert!(errs[7].contains("not numeric"), "{errs:?}");
        let none = fill("{{value}}", &row("a", None), &sources()).unwrap_err();
        assert!(none[0].contains("no typed value"), "{none:?}");
    }

    #[test]
    fn malformed_placeholders_are_syntax_errors() {
        for bad in [
            "{{cell dist}}",
            "{{frobnicate x}}",
            "{{value a b}}",
            "{{param}}",
            "{{count}}",
            "{{value a xi=0}}",
            "{{cell dist x \"open}}",
            "open {{value",
            "close }} only",
            "{{value .x}}",
        ] {
            assert!(parse(bad).is_err(), "{bad} parsed");
        }
    }

    #[test]
    fn numbers_show_three_significant_digits_unless_told() {
        let f = Format::default();
        assert_eq!(number(0.72164, f), "0.722");
        assert_eq!(number(45.5, f), "45.5");
        assert_eq!(number(16.0, f), "16");
        assert_eq!(number(0.1000000001, f), "0.1");
        assert_eq!(number(1939.4, f), "1939");
        assert_eq!(number(-2.5, f), "-2.5");
        assert_eq!(number(8.881784197001252e-16, f), "8.88e-16");
        assert_eq!(number(2.000000000279556e-6, f), "2e-6");
        let pct = Format {
            percent: true,
            decimals: Some(1),
            abs: false,
        };
        assert_eq!(number(0.0466, pct), "4.7");
    }

    #[test]
    fn hand_typed_results_are_found_and_names_and_references_pass() {
        let clean = "Sec. III-B and Fig. 9a (Figs. 7-8, eqs. (2)-(3), Table 2): alpha1 near pi/2 in 3D, 2pi - eps, \
                     see two-drones/tangent-above-pi-2 and fig9-joint-share; drone 1's heading and drones 1 and 2; \
                     the {{cell dist xi formation=plane}} step, \
                     xi_0 at {{param step}} m.";
        assert_eq!(hand_typed_numbers(clean), Vec::<String>::new());
        let typed = "gains 0.5 m at xi = 0.1 (n = 2), ratio 1.14, 12m/s, 98.7-99.2 %, 1e-6 v, Fig. 9, 3 runs, 2 pi";
        assert_eq!(
            hand_typed_numbers(typed),
            [
                "0.5",
                "0.1",
                "2",
                "1.14",
                "12m/s",
                "98.7-99.2",
                "1e-6",
                "3",
                "2"
            ]
        );
    }

    #[test]
    fn evidence_names_a_column_or_a_claims_readings_and_must_exist() {
        let src = sources();
        let ok = [
            "dist:xi",
            "st/dist:hurt",
            "readings:st/a",
            "claims:status_x",
        ];
        let parsed: Vec<_> = ok.iter().map(|e| parse_evidence(e).unwrap()).collect();
        assert_eq!(parsed[0].qualified("st"), "st/dist:xi");
        assert_eq!(
            parsed[2],
            Evidence::Readings {
                claim: "st/a".into()
            }
        );
        assert!(parsed[0].check("st", &src).is_ok());
        assert!(parsed[1].check("st", &src).is_ok());
        assert!(parsed[2].check("st", &src).is_ok());
        assert!(
            parsed[3]
                .check("st", &src)
                .unwrap_err()
                .contains("no column")
        );
        let missing = parse_evidence("readings:other/b").unwrap();
        assert!(
            missing
                .check("st", &src)
                .unwrap_err()
                .contains("no rows in readings")
        );
        for bad in ["dist", ":x", "dist:", "  :  "] {
            assert!(parse_evidence(bad).is_err(), "{bad}");
        }
    }
}
