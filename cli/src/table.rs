//! The rows of a CSV file (csv crate), each with its line number, so that errors name file:line:column.
//!
//! Quoting is off (a cell is the text between two commas, as the files are written); blank lines and
//! comment lines (first non-blank character `#`) are skipped. Cells are kept as written: the readers
//! trim them and parse numbers with `str::parse::<f64>`.

use csv::{ReaderBuilder, StringRecord};

/// Every non-blank, non-comment row of `text` with its line number (1-based); the first is the header.
pub fn rows(text: &str, path: &str) -> Result<Vec<(u64, StringRecord)>, String> {
    let mut reader = ReaderBuilder::new().has_headers(false).flexible(true).quoting(false).from_reader(text.as_bytes());
    let mut rows = Vec::new();
    // Line numbers from the records' byte offsets (csv's own count skips comment lines); a record's
    // offset can sit on the line break before it.
    let (mut line, mut counted) = (1, 0);
    for record in reader.records() {
        let record = record.map_err(|e| format!("{path}: {e}"))?;
        let first = record.get(0).unwrap_or("").trim_start();
        if (record.len() == 1 && first.is_empty()) || first.starts_with('#') {
            continue;
        }
        let mut start = record.position().map_or(counted, |p| p.byte() as usize);
        while matches!(text.as_bytes().get(start), Some(b'\r' | b'\n')) {
            start += 1;
        }
        line += text.as_bytes()[counted..start].iter().filter(|&&b| b == b'\n').count() as u64;
        counted = start;
        rows.push((line, record));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    #[test]
    fn line_numbers_count_blank_and_comment_lines() {
        let text = "# a comment\na,b\n\n   \n  # indented, comment\n1,2\r\n3\n";
        let rows = super::rows(text, "f.csv").unwrap();
        let lines: Vec<(u64, Vec<&str>)> = rows.iter().map(|(l, r)| (*l, r.iter().collect())).collect();
        assert_eq!(lines, vec![(2, vec!["a", "b"]), (6, vec!["1", "2"]), (7, vec!["3"])]);
        let rows = super::rows("a,b\r\n\r\n1,2\r\n# c, d\r\n3, \"4\r\n", "f.csv").unwrap();
        let lines: Vec<(u64, Vec<&str>)> = rows.iter().map(|(l, r)| (*l, r.iter().collect())).collect();
        assert_eq!(lines, vec![(1, vec!["a", "b"]), (3, vec!["1", "2"]), (5, vec!["3", " \"4"])]);
    }
}
