//! The URL's query parameters, checked as the CLI checks its flags: `by` as `fbpack query
//! --by` (parameter names from a fixed list), `where` as `--where` (the scheduler's
//! [`Filter`] parser: a known parameter, an operator and a number or `null`), `figure`
//! against the figures there are. Anything else is refused, naming the parameter and
//! its value. Nothing from the URL becomes SQL text: names map onto [`Param`]s, values
//! are bound as numbers.

use fbpack_scheduler::study::sweep::Param;
use fbpack_stats::select::Filter;

/// The checked parameters of a page or API call.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrlParams {
    /// `by=gamma1,eps`: the grouping of the table (default: the study's grid).
    pub by: Option<Vec<Param>>,
    /// `where=eps_r=0.02` (repeatable, or comma-separated): conditions on the jobs.
    pub filters: Vec<Filter>,
    /// `figure=fig4`: which figure.
    pub figure: Option<String>,
}

/// The query parameters of the study's page and table: its grouping, conditions and figure.
pub const TABLE_PARAMS: &[&str] = &["by", "where", "figure"];

/// The query parameters of a figure: which one, the conditions on its jobs, and a
/// cache-busting version.
pub const FIGURE_PARAMS: &[&str] = &["figure", "where", "v"];

/// The query parameters of a job's history figure: a cache-busting version.
pub const HISTORY_PARAMS: &[&str] = &["v"];

/// The query parameters of a study's table as a file: its grouping and conditions.
pub const DOWNLOAD_PARAMS: &[&str] = &["by", "where"];

/// The longest query string taken (a page's own links are far shorter).
const MAX_QUERY: usize = 2000;

/// Parses a raw query string, taking only the parameters in `allowed` and figure names in
/// `figures`. The error names the parameter and the value.
pub fn parse(raw: Option<&str>, allowed: &[&str], figures: &[&str]) -> Result<UrlParams, String> {
    let mut out = UrlParams::default();
    let Some(raw) = raw else {
        return Ok(out);
    };
    if raw.len() > MAX_QUERY {
        return Err(format!(
            "the query string is {} bytes long; at most {MAX_QUERY} are taken",
            raw.len()
        ));
    }
    for (key, value) in form_urlencoded::parse(raw.as_bytes()) {
        if !allowed.contains(&key.as_ref()) {
            return Err(format!(
                "unknown URL parameter `{key}`{}",
                if allowed.is_empty() {
                    " (this page takes none)".to_string()
                } else {
                    format!(" (this page takes: {})", allowed.join(", "))
                }
            ));
        }
        match key.as_ref() {
            "by" => {
                let mut by = Vec::new();
                for name in value.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                    let p = Param::from_name(name).ok_or_else(|| {
                        format!(
                            "URL parameter `by`: unknown parameter `{name}`: the parameters are {}",
                            Param::SETTABLE.map(|p| p.name()).join(", ")
                        )
                    })?;
                    if !by.contains(&p) {
                        by.push(p);
                    }
                }
                // `by=` (empty) is the default grouping, as when the flag is left out
                out.by = (!by.is_empty()).then_some(by);
            }
            "where" => {
                for part in value.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                    let f = part
                        .parse::<Filter>()
                        .map_err(|e| format!("URL parameter `where`: {e}"))?;
                    out.filters.push(f);
                }
            }
            "figure" => {
                if !figures.contains(&value.as_ref()) {
                    return Err(format!(
                        "URL parameter `figure`: `{value}` is not a figure (the figures: {})",
                        figures.join(", ")
                    ));
                }
                out.figure = Some(value.into_owned());
            }
            // a cache-buster the page adds to figure URLs: digits only
            "v" => {
                if value.is_empty()
                    || !value.bytes().all(|b| b.is_ascii_digit())
                    || value.len() > 20
                {
                    return Err(format!(
                        "URL parameter `v`: `{value}` is not a whole number"
                    ));
                }
            }
            other => unreachable!("`{other}` is allowed but not handled"),
        }
    }
    Ok(out)
}

/// The parameters as a query string again (for the links a page makes to itself).
pub fn where_text(filters: &[Filter]) -> String {
    filters
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: &[&str] = &["by", "where", "figure", "v"];
    const FIGS: &[&str] = &["fig2", "fig3"];

    #[test]
    fn good_parameters_parse() {
        let p = parse(
            Some("by=gamma1,%20eps&where=eps_r%3D0.02&where=gamma1>%3D1,n=150&figure=fig3&v=12"),
            ALL,
            FIGS,
        )
        .unwrap();
        assert_eq!(p.by, Some(vec![Param::Gamma1, Param::Eps]));
        assert_eq!(
            where_text(&p.filters),
            "eps_r=0.02,gamma1>=1,n=150",
            "{p:?}"
        );
        assert_eq!(p.figure.as_deref(), Some("fig3"));
        assert_eq!(parse(None, ALL, FIGS).unwrap(), UrlParams::default());
        assert_eq!(parse(Some("by="), ALL, FIGS).unwrap().by, None);
    }

    #[test]
    fn bad_parameters_name_the_parameter_and_the_value() {
        for (q, want) in [
            ("by=temp", "URL parameter `by`: unknown parameter `temp`"),
            (
                "by=gamma1;DROP%20TABLE%20jobs",
                "unknown parameter `gamma1;DROP TABLE jobs`",
            ),
            (
                "where=eps=x",
                "URL parameter `where`: bad condition `eps=x`",
            ),
            (
                "where=1=1%20OR%201",
                "URL parameter `where`: bad condition `1=1 OR 1`",
            ),
            ("where=eps=0.1%20OR%201=1", "`0.1 OR 1=1` is not a number"),
            (
                "figure=fig9",
                "`fig9` is not a figure (the figures: fig2, fig3)",
            ),
            ("v=1e3", "URL parameter `v`: `1e3` is not a whole number"),
            (
                "sort=phi",
                "unknown URL parameter `sort` (this page takes: by, where",
            ),
        ] {
            let e = parse(Some(q), ALL, FIGS).unwrap_err();
            assert!(e.contains(want), "{q}: {e}");
        }
        let e = parse(Some("by=gamma1"), &[], FIGS).unwrap_err();
        assert!(
            e.contains("unknown URL parameter `by` (this page takes none)"),
            "{e}"
        );
        let long = format!("where={}", "n=1,".repeat(600));
        assert!(parse(Some(&long), ALL, FIGS)
            .unwrap_err()
            .contains("at most 2000"));
    }
}
