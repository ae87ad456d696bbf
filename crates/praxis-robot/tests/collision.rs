//! Collision checks: free and self-colliding poses, the floor, allowed and adjacent pairs.

mod common;

use praxis_robot::{CollisionChecker, Contact, bundled};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::*;

// ---------------------------------------------------------------------------------------
// Collision checks

#[test]
fn rest_pose_is_collision_free() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    assert!(c.check(m.rest_pose()).unwrap().is_free());
    assert!(c.check(&[0.0; 9]).unwrap().is_free(), "zero pose");
}

#[test]
fn folded_pose_self_collides() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    // Elbow folded fully: the hand comes back onto the upper arm.
    let q = [0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.04, 0.04];
    let report = c.check(&q).unwrap();
    let hand = m.link_id("panda_hand").unwrap();
    let link3 = m.link_id("panda_link3").unwrap();
    assert!(
        report
            .contacts
            .contains(&Contact::SelfCollision { a: link3, b: hand }),
        "{report:?}"
    );
    let mut scratch = c.scratch();
    assert!(c.check_with(&q, &mut scratch).unwrap().is_some());
    assert!(c.check_with(m.rest_pose(), &mut scratch).unwrap().is_none());
}

#[test]
fn pose_below_the_floor_is_flagged() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    // Shoulder pitched fully forward with the elbow stretched: the wrist goes through the floor.
    let q = [0.0, 1.8, 0.0, -0.1, 0.0, 1.5, 0.0, 0.04, 0.04];
    let report = c.check(&q).unwrap();
    let floor: Vec<_> = report
        .contacts
        .iter()
        .filter_map(|c| match c {
            Contact::Floor { link, lowest_z } => Some((*link, *lowest_z)),
            _ => None,
        })
        .collect();
    assert!(!floor.is_empty(), "{report:?}");
    assert!(floor.iter().all(|(_, z)| *z < 0.0));
}

#[test]
fn allowed_and_adjacent_pairs_are_not_reported() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..2000 {
        let q = random_pose(&m, &mut rng);
        for contact in c.check(&q).unwrap().contacts {
            if let Contact::SelfCollision { a, b } = contact {
                assert!(!m.is_contact_allowed(a, b));
            }
        }
    }
}

#[test]
fn links_joined_through_a_geometry_less_frame_are_adjacent() {
    let text = r#"<robot name="r">
      <link name="a"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="mid"/>
      <link name="b"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="c"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="mid"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="f" type="fixed"><parent link="mid"/><child link="b"/></joint>
      <joint name="g" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.15"/></joint>
    </robot>"#;
    let m = from_str(text).unwrap();
    let id = |n: &str| m.link_id(n).unwrap();
    // `mid` hangs on a revolute joint, so a/b are not joined through fixed joints only…
    assert!(!m.are_adjacent(id("a"), id("b")));
    // …but b/c are parent and child.
    assert!(m.are_adjacent(id("b"), id("c")));
    let text = text.replace(
        r#"<joint name="j" type="revolute">"#,
        r#"<joint name="j" type="fixed">"#,
    );
    let m = from_str(&text).unwrap();
    assert!(m.are_adjacent(m.link_id("a").unwrap(), m.link_id("b").unwrap()));
    assert!(!m.are_adjacent(m.link_id("a").unwrap(), m.link_id("c").unwrap()));
    let c = CollisionChecker::new(&m).unwrap();
    // a and c overlap (0.15 apart, radii 0.1) and are not adjacent.
    assert_eq!(c.check(&[]).unwrap().contacts.len(), 1);
}
