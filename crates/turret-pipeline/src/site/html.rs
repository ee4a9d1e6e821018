//! The few HTML pieces every page shares: escaping, the page frame with its
//! navigation, and status badges.

use std::fmt::Write as _;

/// `s` escaped for HTML text and double-quoted attribute values.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    pulldown_cmark_escape::escape_html(&mut out, s).expect("writing to a String cannot fail");
    out
}

/// The anchor of a claim on its stage's page (`one-drone/gamma-max` ->
/// `claim-gamma-max`).
pub fn claim_anchor(claim_id: &str) -> String {
    let local = claim_id.rsplit('/').next().unwrap_or(claim_id);
    format!("claim-{}", slug(local))
}

/// Where a claim is stated: its stage's page and its anchor there.
pub fn claim_href(stage: &str, claim_id: &str) -> String {
    format!("{}#{}", page_of(stage), claim_anchor(claim_id))
}

/// The file name of a stage's page.
pub fn page_of(stage: &str) -> String {
    format!("{}.html", slug(stage))
}

/// Lower-case letters, digits and `-` only: safe in ids, classes and file names.
pub fn slug(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// A status as a coloured badge (`st-<status>` in the stylesheet).
pub fn badge(status: &str) -> String {
    format!(
        "<span class=\"st st-{}\">{}</span>",
        slug(status),
        esc(status)
    )
}

/// One entry of the navigation bar.
pub struct NavItem {
    pub href: String,
    pub label: String,
}

/// A whole page: head (with the stylesheet), the navigation bar (the entry
/// whose href is `current` marked), `body`, and the script at the end.
pub fn page(title: &str, nav: &[NavItem], current: &str, body: &str) -> String {
    let mut out = String::with_capacity(body.len() + 4096);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<link rel=\"icon\" href=\"data:,\">\n\
         <link rel=\"stylesheet\" href=\"assets/site.css\">\n</head>\n<body>\n<nav class=\"top\">",
        esc(title)
    );
    for item in nav {
        let cls = if item.href == current {
            " class=\"here\""
        } else {
            ""
        };
        let _ = write!(
            out,
            "<a href=\"{}\"{cls}>{}</a>",
            esc(&item.href),
            esc(&item.label)
        );
    }
    let _ = write!(
        out,
        "</nav>\n<main>\n{body}\n</main>\n<script src=\"assets/site.js\"></script>\n</body>\n</html>\n"
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_and_slugs() {
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert_eq!(slug("Fig. 9 (a/b)"), "fig-9-a-b");
        assert_eq!(claim_anchor("one-drone/gamma-max"), "claim-gamma-max");
        assert_eq!(
            claim_href("two-drones", "two-drones/r_perp"),
            "two-drones.html#claim-r-perp"
        );
    }
}
