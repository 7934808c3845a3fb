//! The pages' HTML: a shell per view (the page script fills it from the JSON API and keeps
//! it live), and the error pages. Every value from the database or the URL is escaped.

use crate::assets::IMPORT_MAP;

/// Escapes text for HTML element content and quoted attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// Percent-encodes a path segment (a study name in a link).
pub fn segment(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.' | b'~') {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Where a page sits: the links of its breadcrumb trail.
pub struct Trail<'a> {
    /// The study, if the page is one's or a job's (linked).
    pub study: Option<&'a str>,
    /// The job id, if the page is a job's.
    pub job: Option<&'a str>,
}

fn head(title: &str) -> String {
    format!(
        r#"<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} · fbpack</title>
<link rel="stylesheet" href="/assets/style.css">
<script type="importmap">{IMPORT_MAP}</script>
<script type="module" src="/assets/app.js"></script>
</head>
"#,
        title = escape(title),
    )
}

fn header(db: &str, trail: &Trail<'_>) -> String {
    let mut crumbs = String::from(r#"<a href="/">studies</a>"#);
    if let Some(s) = trail.study {
        crumbs.push_str(&format!(
            r#" › <a href="/study/{}">{}</a>"#,
            segment(s),
            escape(s)
        ));
    }
    if let Some(j) = trail.job {
        crumbs.push_str(&format!(
            r#" › <a href="/job/{}">job {}</a>"#,
            segment(j),
            escape(&j[..j.len().min(12)])
        ));
    }
    format!(
        r#"<header><span class="brand">fbpack</span> <nav>{crumbs}</nav> <span class="db" title="the database, read-only">{}</span> <span id="live" class="live"></span></header>
"#,
        escape(db)
    )
}

/// The page of one view: `view` tells the script what to fill (`studies`, `study`,
/// `job`), `data` becomes `data-*` attributes of the body (escaped), `main` is the
/// page's skeleton.
pub fn page(
    title: &str,
    db: &str,
    trail: &Trail<'_>,
    view: &str,
    data: &[(&str, &str)],
    main: &str,
) -> String {
    let attrs: String = data
        .iter()
        .map(|(k, v)| format!(r#" data-{k}="{}""#, escape(v)))
        .collect();
    format!(
        "{}<body data-view=\"{view}\"{attrs}>\n{}<main>\n{main}\n</main>\n</body>\n</html>\n",
        head(title),
        header(db, trail)
    )
}

/// An error page: what went wrong (`message`, escaped) under a heading, the pages there
/// are instead (`links`: path and name), and a link back.
pub fn error_page(
    status: u16,
    heading: &str,
    message: &str,
    links: &[(String, String)],
    db: &str,
) -> String {
    let trail = Trail {
        study: None,
        job: None,
    };
    let list: String = if links.is_empty() {
        String::new()
    } else {
        let items: String = links
            .iter()
            .map(|(href, name)| {
                format!("<li><a href=\"{}\">{}</a></li>", escape(href), escape(name))
            })
            .collect();
        format!("<ul id=\"instead\">{items}</ul>\n")
    };
    format!(
        "{}<body data-view=\"error\" data-status=\"{status}\">\n{}<main>\n<h1>{}</h1>\n<p class=\"error\" id=\"error\">{}</p>\n{list}<p><a href=\"/\">All studies</a></p>\n</main>\n</body>\n</html>\n",
        head(heading),
        header(db, &trail),
        escape(heading),
        escape(message)
    )
}

/// The skeleton of the studies list.
pub const STUDIES_MAIN: &str = r#"<h1>Studies</h1>
<div class="scroll"><table id="studies" class="grid">
<thead><tr><th>study</th><th>description</th><th>progress</th><th>done</th><th>running</th><th>pending</th><th>failed</th><th>total</th><th>CPU s (done)</th><th>ETA</th></tr></thead>
<tbody></tbody>
</table></div>
<p id="empty" class="note" hidden>No studies in this database yet: <code>fbpack run SWEEP.toml</code> adds one.</p>
<p class="note">A study named <code>stage-FIGURE-…</code> is one stage of a figure's study (the dataset was run in stages, <code>scripts/run-reproduction</code>): it is listed under that study, marked ↳.</p>
<p class="note">ETA: the CPU seconds still to run (each job estimated as by <code>fbpack run --dry-run</code>) over the jobs running now.</p>"#;

/// The skeleton of a study's page.
pub fn study_main(name: &str, by: &str, where_: &str) -> String {
    let mut q = form_urlencoded::Serializer::new(String::new());
    if !by.is_empty() {
        q.append_pair("by", by);
    }
    if !where_.is_empty() {
        q.append_pair("where", where_);
    }
    let q = q.finish();
    let qs = if q.is_empty() { q } else { format!("?{q}") };
    format!(
        r#"<h1>Study <span id="name">{name}</span></h1>
<p id="description" class="note"></p>
<div class="scroll"><table id="summary" class="grid">
<thead><tr><th>progress</th><th>done</th><th>running</th><th>pending</th><th>failed</th><th>total</th><th>CPU s (done)</th><th>ETA</th></tr></thead>
<tbody></tbody>
</table></div>
<section class="cols">
<div class="col figure-col">
<h2>Figure</h2>
<p id="figures" class="tabs"></p>
<div id="figure-box"><img id="figure" alt="the study's figure" hidden><p id="figure-error" class="note" hidden></p></div>
<p class="note"><span id="figure-links"></span> Drawn by the code of <code>fbpack plot</code>; redrawn when a job finishes. Only the figures this study can be drawn as are offered.</p>
</div>
<div class="col">
<h2>Grid points</h2>
<form id="table-form" method="get">
<label>by <input name="by" value="{by}" placeholder="grid parameters" size="18"></label>
<label>where <input name="where" value="{where_}" placeholder="e.g. eps_r=0.02" size="18"></label>
<button type="submit">show</button>
</form>
<p id="where-note" class="note" hidden></p>
<div class="scroll"><table id="table" class="grid"><thead></thead><tbody></tbody></table></div>
<p id="table-empty" class="note" hidden>No finished jobs match yet.</p>
<p class="note">What <code>fbpack query</code> prints: per grid point, the finished jobs' mean ± standard error. Download: <a id="csv" href="/study/{seg}/query.csv{qs}">CSV</a> · <a id="json" href="/study/{seg}/query.json{qs}">JSON</a> (<code>fbpack query --study {name} --format csv</code> or <code>json</code>, without its contact columns).</p>
</div>
</section>
<h2>Running jobs</h2>
<div class="scroll"><table id="running" class="grid"><thead><tr><th>job</th><th>parameters</th><th>iteration</th><th>η_act</th><th>reported</th><th>runner</th></tr></thead><tbody></tbody></table></div>
<p id="running-empty" class="note" hidden>No job of this study is running.</p>
<h2>Jobs</h2>
<p class="note">Click a column's heading to sort by it (again: the other way).</p>
<div class="scroll"><table id="jobs" class="grid sortable"><thead></thead><tbody></tbody></table></div>
<p id="jobs-more" class="note" hidden></p>"#,
        name = escape(name),
        seg = segment(name),
        qs = escape(&qs),
        by = escape(by),
        where_ = escape(where_)
    )
}

/// The skeleton of a job's page.
pub fn job_main(id: &str) -> String {
    format!(
        r#"<h1 class="job-heading">Job <code id="job-id">{id}</code> <span id="status" class="status"></span></h1>
<p id="studies-of" class="note"></p>
<p id="error-message" class="error" hidden></p>
<section class="cols">
<div class="col">
<h2>Parameters</h2>
<table id="params" class="kv"><tbody></tbody></table>
<h2>Result</h2>
<table id="result" class="kv"><tbody></tbody></table>
<p id="result-none" class="note" hidden></p>
</div>
<div class="col">
<h2>Packing</h2>
<div id="viewer-box">
<canvas id="viewer" width="640" height="520"></canvas>
<p id="viewer-note" class="note" hidden></p>
</div>
<p id="viewer-controls" class="controls">colour by <select id="colour"><option value="species">species</option><option value="orientation">orientation</option></select>
<button id="reset" type="button">reset view</button> <a id="download" href="/api/job/{id}/packing" download="packing-{short}.json">packing JSON</a></p>
<p class="note">Drag to rotate, wheel to zoom, right-drag to pan. The box is one periodic cell; particles are drawn at their final (overlap-free) size. Orientation colours: |u_x|, |u_y|, |u_z| as red, green, blue.</p>
<p id="legend" class="note"></p>
</div>
</section>
<h2>History</h2>
<div id="history-box" class="scroll"><img id="history" alt="η_nom and η_act against iteration" hidden><p id="history-note" class="note" hidden></p></div>"#,
        id = escape(id),
        short = escape(&id[..id.len().min(12)])
    )
}

#[cfg(test)]
mod tests {
    use super::{escape, segment};

    #[test]
    fn escaping_leaves_no_markup() {
        assert_eq!(
            escape(r#"<script>alert("x")</script> & 'y'"#),
            "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39;"
        );
        assert_eq!(segment("fig3-quick"), "fig3-quick");
        assert_eq!(segment("a b/../c"), "a%20b%2F..%2Fc");
    }
}
