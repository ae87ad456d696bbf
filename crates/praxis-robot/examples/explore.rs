use praxis_robot::*;
use rand::{Rng, SeedableRng};
fn main() {
    let m = bundled::panda();
    let c = CollisionChecker::new(&m).unwrap();
    println!("pairs {}", c.pair_count());
    let r = c.check(m.rest_pose()).unwrap();
    for x in &r.contacts { println!("rest: {}", x.describe(&m)); }
    let zero = vec![0.0; 9];
    for x in &c.check(&zero).unwrap().contacts { println!("zero: {}", x.describe(&m)); }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut counts = std::collections::BTreeMap::new();
    let n = 20000;
    for _ in 0..n {
        let q: Vec<f64> = (0..9).map(|i| { let l = m.actuated_joint(i).limits.unwrap(); rng.random_range(l.lower..=l.upper) }).collect();
        let r = c.check(&q).unwrap();
        for x in &r.contacts {
            let k = match x { Contact::Floor{link,..} => format!("floor {}", m.link(*link).name), _ => x.describe(&m) };
            *counts.entry(k).or_insert(0) += 1;
        }
        if r.is_free() { *counts.entry("FREE".to_string()).or_insert(0) += 1; }
    }
    for (k, v) in counts { println!("{:6.3} {}", v as f64 / n as f64, k); }
}
