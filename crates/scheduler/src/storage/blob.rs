//! The stored forms of packings and checkpoint snapshots: postcard of the kernel's
//! `Packing` and `Snapshot`, whose serde form is that of spheres and rods (the blobs
//! stored before ellipsoids existed read unchanged), followed, for ellipsoids only, by
//! a postcard tail of what the serde form leaves out: each particle's semi-axes and
//! orientation, and a snapshot's orientations (and those the growth phase saved). A blob
//! without a tail is a packing or snapshot of spheres and rods.

use fbpack_kernel::{Packing, Phase, Snapshot};

/// Encodes a packing.
pub fn encode_packing(p: &Packing) -> Result<Vec<u8>, postcard::Error> {
    let mut out = postcard::to_stdvec(p)?;
    if p.particles.iter().any(|q| q.semi_axes.is_some()) {
        let tail: Vec<([f64; 3], [f64; 4])> = p
            .particles
            .iter()
            .map(|q| {
                (
                    q.semi_axes.unwrap_or([0.5 * q.diameter; 3]),
                    q.orientation.unwrap_or([1.0, 0.0, 0.0, 0.0]),
                )
            })
            .collect();
        out.extend(postcard::to_stdvec(&tail)?);
    }
    Ok(out)
}

/// Decodes a packing encoded by [`encode_packing`] (or stored before ellipsoids).
pub fn decode_packing(blob: &[u8]) -> Result<Packing, postcard::Error> {
    let (mut p, rest): (Packing, _) = postcard::take_from_bytes(blob)?;
    if !rest.is_empty() {
        let tail: Vec<([f64; 3], [f64; 4])> = postcard::from_bytes(rest)?;
        if tail.len() != p.particles.len() {
            return Err(postcard::Error::DeserializeBadEncoding);
        }
        for (q, (s, o)) in p.particles.iter_mut().zip(tail) {
            q.semi_axes = Some(s);
            q.orientation = Some(o);
        }
    }
    Ok(p)
}

/// Encodes a snapshot.
pub fn encode_snapshot(s: &Snapshot) -> Vec<u8> {
    let mut out = postcard::to_stdvec(s).expect("a snapshot of plain numbers encodes");
    if !s.orientations.is_empty() {
        let saved: &[[f64; 4]] = match &s.phase {
            Phase::Grow { saved_quat, .. } => saved_quat,
            _ => &[],
        };
        let tail = (&s.orientations, saved);
        out.extend(postcard::to_stdvec(&tail).expect("plain numbers encode"));
    }
    out
}

/// Decodes a snapshot encoded by [`encode_snapshot`] (or stored before ellipsoids).
pub fn decode_snapshot(blob: &[u8]) -> Result<Snapshot, postcard::Error> {
    let (mut s, rest): (Snapshot, _) = postcard::take_from_bytes(blob)?;
    if !rest.is_empty() {
        let (orientations, saved): (Vec<[f64; 4]>, Vec<[f64; 4]>) = postcard::from_bytes(rest)?;
        s.orientations = orientations;
        if let Phase::Grow { saved_quat, .. } = &mut s.phase {
            *saved_quat = saved;
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fbpack_kernel::param::{Param, Settings, Value};
    use fbpack_kernel::Packer;

    fn packer(alpha: Option<f64>) -> Packer {
        let mut s = Settings::new()
            .with(Param::N, Value::Int(200))
            .with(Param::NTau, Value::Float(300.0));
        if let Some(a) = alpha {
            s.set(Param::Alpha, Value::Float(a));
        }
        let r = s.resolve().unwrap();
        Packer::new(r.scene().unwrap(), 1)
    }

    #[test]
    fn ellipsoid_packings_and_snapshots_round_trip_with_their_tail() {
        let mut p = packer(Some(1.5));
        p.step(20);
        let snap = p.snapshot();
        assert!(!snap.orientations.is_empty());
        let back = decode_snapshot(&encode_snapshot(&snap)).unwrap();
        assert!(back.bit_identical(&snap));
        p.run_to_end();
        let pk = p.packing().unwrap();
        let back = decode_packing(&encode_packing(&pk).unwrap()).unwrap();
        assert_eq!(
            format!("{:?}", back.particles),
            format!("{:?}", pk.particles)
        );
        assert!(back.particles[0].semi_axes.is_some());
    }

    #[test]
    fn sphere_blobs_keep_the_form_stored_before_ellipsoids() {
        let mut p = packer(None);
        p.run_to_end();
        let pk = p.packing().unwrap();
        let blob = encode_packing(&pk).unwrap();
        // no tail: exactly postcard of the packing
        assert_eq!(blob, postcard::to_stdvec(&pk).unwrap());
        let back = decode_packing(&blob).unwrap();
        assert_eq!(back, pk);
        let snap = p.snapshot();
        assert_eq!(encode_snapshot(&snap), postcard::to_stdvec(&snap).unwrap());
    }
}
