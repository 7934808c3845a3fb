//! Steps of the contact maximisation on random near-contact pairs (a diagnostic).
use fbpack_kernel::rng::PortableRng;
use fbpack_kernel::shape::ellipsoid::{contact, shape_matrix};
fn main() {
    let mut rng = PortableRng::new(1);
    let mut hist = [0u64; 61];
    let mut shown = 0;
    for _ in 0..200000 {
        let s = [0.5, 0.5, 0.65];
        let (qa, qb) = (rng.unit_quaternion(), rng.unit_quaternion());
        let (ma, mb) = (shape_matrix(qa, s), shape_matrix(qb, s));
        let r = rng.unit_vector() * (0.9 + 0.4 * rng.uniform());
        let c = contact(r, &ma, &mb);
        if c.f < 1.0 {
            hist[c.steps as usize] += 1;
            if c.steps > 8 && shown < 3 {
                shown += 1;
                println!("{c:?} r {r:?}");
            }
        }
    }
    println!("{:?}", &hist[..15]);
}
