//! `railstab map` and `bifurcation` through the real binary: the critical-speed table they
//! print at the end.

mod common;
use common::ok;

/// The table on stdout says what critical.csv says, one line per radius.
fn assert_table_matches_csv(stdout: &str, csv: &str) {
    let mut lines = stdout.lines();
    assert!(
        lines.next().unwrap().starts_with("radius "),
        "no header: {stdout}"
    );
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let table: Vec<&str> = lines.collect();
    assert_eq!(table.len(), rows.len(), "{stdout}");
    for (line, row) in table.iter().zip(&rows) {
        let cells: Vec<&str> = row.splitn(4, ',').collect();
        let radius = match cells[0] {
            "inf" => "straight".to_string(),
            r => format!("{r} m"),
        };
        let speed = |s: &str| if s.is_empty() { "—" } else { s }.to_string();
        let words: Vec<&str> = line.split_whitespace().collect();
        let at = if radius == "straight" { 1 } else { 2 };
        assert!(line.starts_with(&radius), "{line} / {row}");
        assert_eq!(words[at], speed(cells[1]), "v_n: {line} / {row}");
        assert_eq!(words[at + 1], speed(cells[2]), "v_s: {line} / {row}");
        assert_eq!(
            words[at + 2..].join(" "),
            cells[3].replace(';', "; "),
            "flags: {line} / {row}"
        );
    }
}

#[test]
fn map_and_bifurcation_print_the_critical_speeds() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let mut tiny = common::TINY_SWEEP.to_vec();
    tiny.extend(["-o", out]);
    let mut map = vec!["map", "--radii", "600,inf"];
    map.extend(&tiny);
    let printed = ok(&map);
    let stdout = String::from_utf8(printed.stdout).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("critical.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert_table_matches_csv(&stdout, &csv);
    let mut bifurcation = vec!["bifurcation", "--radius", "600"];
    bifurcation.extend(&tiny);
    let printed = ok(&bifurcation);
    let stdout = String::from_utf8(printed.stdout).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("bifurcation_critical.csv")).unwrap();
    assert_table_matches_csv(&stdout, &csv);
    assert!(
        stdout.lines().nth(1).unwrap().starts_with("600 m"),
        "{stdout}"
    );
}
