//! The pitch's fitness (paper Eq 9) and the "reasonable pitch" test (§III.C).

/// k1 of Eq 9 (paper: 1).
pub const K1: f64 = 1.0;
/// k2 of Eq 9 (paper: 200).
pub const K2: f64 = 200.0;

/// Eq 9: `f = k1/(0.1 + d) + k2/(1 + |w|)`, `d` the distance from the target in square
/// coordinates, `w` the waist turning angle **in revolutions** (1 rev = 360°).
///
/// The paper leaves the unit of `w` open. With k2 = 200 the waist term spans up to 200 while
/// the accuracy term spans 10 − 0.9; the unit decides which wins. A side column of the
/// default square needs a turn of about 8°: in radians (0.14) the waist term drops by 24.5
/// from a straight waist, in degrees by 178 — either way an accurate pitch scores below a
/// miss with the waist straight, and PSO would learn to stop turning. In revolutions
/// (0.022) it drops by 4.3, less than the accuracy term gains between a miss by a board
/// (2.3) and a hit (≥ 8.7), while a smaller turn still wins among pitches of equal accuracy
/// — the paper's stated intent ("hit the target accurately with a low turning angle").
pub fn fitness(d: f64, waist_rad: f64) -> f64 {
    let w_rev = waist_rad.abs() / std::f64::consts::TAU;
    K1 / (0.1 + d) + K2 / (1.0 + w_rev)
}

/// Whether the waist turned toward the target's side (§III.C): a target left of the
/// centre column needs a turn to the left (w > 0), one right of it a turn to the right
/// (w < 0); for the centre column any turn agrees.
pub fn waist_agrees(target_u: f64, waist_rad: f64) -> bool {
    in_centre_column(target_u) || (0.5 - target_u) * waist_rad > 0.0
}

/// Whether square coordinate `u` lies in the centre column (|u − ½| ≤ 1/6), where any
/// waist turn agrees with the target's side.
pub fn in_centre_column(u: f64) -> bool {
    (u - 0.5).abs() <= 1.0 / 6.0
}
