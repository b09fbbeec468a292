//! A ParaView data collection (`.pvd`): one `<DataSet timestep=".." file=".."/>` per dataset, in order, with
//! the file names relative to the collection (ParaView opens it as a time series).

use std::fmt::Write;

/// `s` with the five XML special characters escaped, for an attribute value.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The `.pvd` text of `datasets` (timestep, file name relative to the collection).
pub fn render(datasets: &[(f64, String)]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n");
    for (time, file) in datasets {
        let _ = writeln!(out, "    <DataSet timestep=\"{time:e}\" group=\"\" part=\"0\" file=\"{}\"/>", escape(file));
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collection_lists_every_dataset() {
        let text = render(&[(0.0, "a_0.vtu".into()), (0.5, "a&b.vtu".into())]);
        assert!(text.contains("<DataSet timestep=\"0e0\" group=\"\" part=\"0\" file=\"a_0.vtu\"/>"), "{text}");
        assert!(text.contains("timestep=\"5e-1\"") && text.contains("file=\"a&amp;b.vtu\""), "{text}");
    }
}
