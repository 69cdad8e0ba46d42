//! Case keys, grids and shards.

use super::fake::small_grid;
use railstab::ensemble::case::{fixed, format_cant_rule, parse_cant_rule};
use railstab::ensemble::{shard, Shard};
use railstab::track::CantRule;

#[test]
fn grid_order_is_radius_then_speed_then_y0() {
    let grid = small_grid().cases().unwrap();
    assert_eq!(grid.len(), 3 * 12 * 2);
    assert_eq!(
        (grid[0].radius_m, grid[0].v_mps, grid[0].y0_m),
        (300.0, 10.0, 0.001)
    );
    assert_eq!(
        (grid[1].radius_m, grid[1].v_mps, grid[1].y0_m),
        (300.0, 10.0, 0.0045)
    );
    assert_eq!((grid[2].radius_m, grid[2].v_mps), (300.0, 15.0));
    assert_eq!(grid[24].radius_m, 1200.0);
    assert!(grid[71].is_straight());
    let mut empty = small_grid();
    empty.speeds.clear();
    assert!(empty.cases().unwrap_err().to_string().contains("speeds"));
    let mut bad = small_grid();
    bad.dt = railstab::simulate::StepRule::Fixed(0.0);
    assert!(bad.cases().unwrap_err().to_string().contains("dt_s"));
}

#[test]
fn keys_use_fixed_precision_and_tell_cases_apart() {
    let grid = small_grid().cases().unwrap();
    let mut a = grid[0].clone();
    let key = a.key();
    a.v_mps += 1e-12; // round-off of a range step: the same case
    assert_eq!(a.key(), key);
    a.v_mps += 1e-5;
    assert_ne!(a.key(), key);
    let keys: std::collections::BTreeSet<_> = grid.iter().map(|c| c.key()).collect();
    assert_eq!(keys.len(), grid.len());
    assert_eq!(key.0[0], "300");
    assert_eq!(grid[71].key().0[0], "inf");
    assert_eq!(fixed(-0.0, 6), "0");
    assert_eq!(fixed(0.1 + 0.2, 6), "0.3");
    assert_eq!(fixed(2.5e-5, 12), "0.000025");
}

#[test]
fn cant_rules_round_trip_through_their_field() {
    for rule in [
        CantRule::Given { cant_m: 0.05 },
        CantRule::default(),
        CantRule::BalancedForEachSpeed { max_cant_m: 0.15 },
    ] {
        assert_eq!(parse_cant_rule(&format_cant_rule(&rule)).unwrap(), rule);
    }
    assert_eq!(
        format_cant_rule(&CantRule::default()),
        "balanced_reference:43:0.16"
    );
    assert!(parse_cant_rule("given").is_err());
    assert!(parse_cant_rule("tilted:1").is_err());
}

#[test]
fn shards_partition_the_grid() {
    let grid = small_grid().cases().unwrap();
    let n = 5;
    let mut seen: Vec<usize> = (1..=n)
        .flat_map(|k| {
            shard(&grid, Shard::new(k, n).unwrap())
                .into_iter()
                .map(|(i, _)| i)
        })
        .collect();
    seen.sort();
    assert_eq!(seen, (0..grid.len()).collect::<Vec<_>>());
    let third: Shard = "3/8".parse().unwrap();
    assert_eq!((third.k(), third.n()), (3, 8));
    assert_eq!(third.indices(20), vec![2, 10, 18]);
    assert_eq!(third.to_string(), "3/8");
    assert_eq!(third.file_name("map.csv"), "map.shard-3-of-8.csv");
    assert_eq!(Shard::all().file_name("map.csv"), "map.csv");
    for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/2"] {
        let err = bad.parse::<Shard>().unwrap_err().to_string();
        assert!(err.contains(bad) && err.contains("K/N"), "{bad}: {err}");
    }
}
