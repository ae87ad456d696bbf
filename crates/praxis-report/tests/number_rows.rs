//! The one reader of hand-written number tables (joint vectors, actions, targets): the
//! header rule, and every refusal naming file and line.

use praxis_report::{ReportError, read_number_rows};

fn table(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("praxis-number-rows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn xy() -> Vec<String> {
    vec!["x".into(), "y".into()]
}

#[test]
fn a_header_is_recognised_and_no_data_row_is_lost() {
    let with = table("with.csv", "x,y\n0.5, 0.25\n\n# note\n1,2\n");
    let rows = read_number_rows(&with, &xy(), |_| false).unwrap();
    assert_eq!(
        rows.iter()
            .map(|r| (r.line, r.values.clone()))
            .collect::<Vec<_>>(),
        vec![(2, vec![0.5, 0.25]), (5, vec![1.0, 2.0])]
    );
    let without = table("without.csv", "0.5,0.25\n1,2\n");
    assert_eq!(
        read_number_rows(&without, &xy(), |_| false).unwrap().len(),
        2
    );
    // A caller's rule makes a numeric-looking first row a header (e.g. joint names "1,2").
    let named = table("named.csv", "1,2\n3,4\n");
    let rows = read_number_rows(&named, &xy(), |c| c == ["1", "2"]).unwrap();
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0].values, vec![3.0, 4.0]);
    // Only the first row can be a header.
    let late = table("late.csv", "1,2\nx,y\n");
    let e = read_number_rows(&late, &xy(), |_| false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("late.csv:2") && e.contains("'x' is not a finite number"),
        "{e}"
    );
}

#[test]
fn bad_tables_are_refused_naming_file_and_line() {
    let cases = [
        (
            "wide.csv",
            "x,y\n1,2,3\n",
            ":2:",
            "expected 2 values (x, y), got 3",
        ),
        (
            "nan.csv",
            "1,2\n1,NaN\n",
            ":2:",
            "value 2 (y): 'NaN' is not a finite number",
        ),
        ("inf.csv", "1,inf\n", ":1:", "'inf' is not a finite number"),
        ("semicolon.csv", "1;2\n", ":1:", "comma-separated"),
        ("tabs.csv", "x,y\n1\t2\n", ":2:", "comma-separated"),
        ("empty.csv", "", "empty.csv:", "no rows of x, y"),
        ("header.csv", "x,y\n", "header.csv:", "no rows of x, y"),
        (
            "accent.csv",
            "1,2\n3,\u{e9}\n",
            ":2:",
            "'\u{e9}' is not a finite number",
        ),
    ];
    for (name, text, at, why) in cases {
        let e = read_number_rows(&table(name, text), &xy(), |_| false).unwrap_err();
        assert!(matches!(e, ReportError::BadCsv { .. }), "{name}: {e:?}");
        let e = e.to_string();
        assert!(e.contains(at) && e.contains(why), "{name}: {e}");
    }
    let bytes = table("bytes.csv", "");
    std::fs::write(&bytes, b"1,2\n3,\xff\n").unwrap();
    let e = read_number_rows(&bytes, &xy(), |_| false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bytes.csv:2") && e.contains("not UTF-8"), "{e}");
    let missing = read_number_rows(std::path::Path::new("/nonexistent/t.csv"), &xy(), |_| false)
        .unwrap_err()
        .to_string();
    assert!(missing.contains("/nonexistent/t.csv"), "{missing}");
}
