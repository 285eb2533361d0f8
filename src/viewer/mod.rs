//! The graphic simulator's page: `page.html` with its style, its scripts
//! (`executed.js`, the executed path off the trace's runs; `page.js`, the
//! rest) and the trace inlined, one file that opens from the file system with no
//! network (see `README.md` here for the page's contract).

use crate::trace::Trace;

const HTML: &str = include_str!("page.html");
const CSS: &str = include_str!("page.css");
const JS: &str = include_str!("page.js");
const EXECUTED_JS: &str = include_str!("executed.js");

/// The trace as the page embeds it, lean: the per-sample tip poses left
/// out (the page computes them from the profile, as it must to be tested
/// against ours), as are sample numbers (their place says them) and empty
/// flags; angles and times (the runs' too) to a millionth. Every `<` is written `\u003c`,
/// so that no text of the program can end the script element it sits in.
fn embedded(trace: &Trace) -> String {
    let micro = |x: f64| serde_json::json!((x * 1e6).round() / 1e6);
    let mut value = serde_json::to_value(trace).expect("a trace serializes");
    if let Some(samples) = value.get_mut("samples").and_then(|s| s.as_array_mut()) {
        for (s, sample) in samples.iter_mut().zip(&trace.samples) {
            let Some(o) = s.as_object_mut() else { continue };
            o.remove("tip");
            o.remove("index");
            if sample.flags.near_limit.is_empty() && sample.flags.error.is_none() {
                o.remove("flags");
            }
            o.insert("t".into(), micro(sample.t));
            let runs = sample.runs.iter().map(|r| {
                serde_json::json!({"motor": r.motor.to_string(), "step": r.step, "start": micro(r.start), "end": micro(r.end)})
            });
            o.insert("runs".into(), serde_json::Value::Array(runs.collect()));
            o.insert(
                "links_deg".into(),
                serde_json::Value::Array(sample.links_deg.iter().map(|x| micro(*x)).collect()),
            );
        }
    }
    serde_json::to_string(&value).expect("JSON values serialize").replace('<', "\\u003c")
}

/// The page, in one pass over the template: nothing substituted into it
/// is searched again.
pub fn page(trace: &Trace) -> String {
    let data = embedded(trace);
    let mut out = String::with_capacity(HTML.len() + CSS.len() + EXECUTED_JS.len() + JS.len() + data.len());
    let mut rest = HTML;
    let parts = [
        ("/*RHINO_CSS*/", CSS),
        ("/*RHINO_EXECUTED_JS*/", EXECUTED_JS),
        ("/*RHINO_JS*/", JS),
        ("/*RHINO_TRACE*/", data.as_str()),
    ];
    while let Some((at, key, with)) =
        parts.iter().filter_map(|(k, w)| rest.find(k).map(|i| (i, *k, *w))).min_by_key(|(i, _, _)| *i)
    {
        out.push_str(&rest[..at]);
        out.push_str(with);
        rest = &rest[at + key.len()..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_template_has_each_placeholder_once_and_the_assets_none() {
        let assets = [super::CSS, super::JS, super::EXECUTED_JS];
        for key in ["/*RHINO_CSS*/", "/*RHINO_EXECUTED_JS*/", "/*RHINO_JS*/", "/*RHINO_TRACE*/"] {
            assert_eq!(super::HTML.matches(key).count(), 1, "{key}");
            assert!(assets.iter().all(|a| !a.contains(key)), "{key}");
        }
        assert!(!super::JS.contains("</script") && !super::EXECUTED_JS.contains("</script"));
        assert!(!super::CSS.contains("</style"));
    }
}
