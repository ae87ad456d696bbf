use praxis_robot::*;
use nalgebra::Point3;
fn main() {
    let m = bundled::panda();
    let k = KinematicTree::new(&m);
    let mut f = k.frames_buffer();
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let q = if args.is_empty() { vec![0.0; 9] } else { args };
    k.forward(&q, &mut f).unwrap();
    for (i, l) in m.links().iter().enumerate() {
        for c in &l.collisions {
            let o = f[i].compose(&Frame::from_isometry(&c.origin));
            let (a, b) = match c.geometry { Geometry::Capsule{length,..} => (o.transform_point(&Point3::new(0.,0.,-length/2.)), o.transform_point(&Point3::new(0.,0.,length/2.))), _ => (o.transform_point(&Point3::origin()), o.transform_point(&Point3::origin())) };
            println!("{:18} {:?} a=({:.3},{:.3},{:.3}) b=({:.3},{:.3},{:.3})", l.name, match c.geometry { Geometry::Capsule{radius,..}|Geometry::Sphere{radius} => radius, _ => 0.0 }, a.x,a.y,a.z,b.x,b.y,b.z);
        }
    }
}
