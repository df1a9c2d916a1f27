//! The PCG hash of `shaders/shared.wgsl`, bit for bit.

/// PCG hash, as `pcg` in `shaders/shared.wgsl`.
pub fn pcg(v: u32) -> u32 {
    let state = v.wrapping_mul(747796405).wrapping_add(2891336453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277803737);
    (word >> 22) ^ word
}

/// Uniform float in [0, 1) from the top 24 bits.
pub fn unit_float(h: u32) -> f32 {
    (h >> 8) as f32 * (1.0 / 16777216.0)
}

/// Uniform float in [-1, 1).
pub fn signed_float(h: u32) -> f32 {
    unit_float(h) * 2.0 - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_stay_in_range_and_spread() {
        let xs: Vec<f32> = (0..10_000).map(|i| unit_float(pcg(i))).collect();
        assert!(xs.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mean = xs.iter().sum::<f32>() / xs.len() as f32;
        assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
        assert!((signed_float(0xffff_ffff) - (1.0 - 2.0 / 16777216.0)).abs() < 1e-7);
        assert_eq!(signed_float(0), -1.0);
    }
}
