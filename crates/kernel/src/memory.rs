//! Memory: what a packing of N particles needs at its peak ([`memory_bytes`], checked
//! against the machine by the scheduler before a run), and the heap bytes of a vector
//! ([`vec_bytes`]) for the packer's own accounting.

/// Peak bytes a packing of `n` particles needs, `gamma_max` the largest aspect ratio (0
/// for spheres): the peak resident memory per particle of `fbpack pack` (N = 2·10⁵, one
/// iteration's lists built, at `4bacf3e`: 384 bytes for spheres, 727 at γ = 0.4, 1326 at
/// γ = 10; the neighbour lists grow with the rods' length; at N = 10⁶, 20 iterations, at
/// `b3bab83`: 354 for spheres, 632 at γ = 0.4) with a margin of about 15 %, plus a fixed
/// 32 MiB for the process. Measured with `/usr/bin/time -f %M fbpack pack --n 200000
/// --gamma G --n-tau 100 --max-iter 30` (docs/PERFORMANCE.md, "Scale").
pub fn memory_bytes(n: usize, gamma_max: f64) -> u64 {
    (n as u64).saturating_mul(bytes_per_particle(gamma_max)) + (32 << 20)
}

/// Bytes per particle in [`memory_bytes`]: 450 for spheres, `800 + 95 γ` for rods.
pub fn bytes_per_particle(gamma_max: f64) -> u64 {
    if gamma_max > 0.0 {
        800 + (95.0 * gamma_max).ceil() as u64
    } else {
        450
    }
}

/// Heap bytes of a vector's buffer (its capacity), for the packer's memory accounting.
pub(crate) fn vec_bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}
