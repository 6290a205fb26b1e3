//! Zhai's ballasted track (Zhai, Wang & Lin 2004, J. Sound Vib. 270:673–683): an Euler–Bernoulli
//! rail in modal coordinates on discrete rail pads, sleepers, ballast blocks coupled to their
//! neighbours by shear springs and dampers, and subgrade springs and dampers.
//!
//! # Unbounded run length: a periodic track
//! The rail is a closed ring of `N` sleeper bays (length `L = N·l_s`) described by Fourier modes
//! instead of the sine modes of a simply supported span. The vehicle runs round and round it, so
//! a run of any length costs the same per simulated second, needs the same memory, and the
//! wheels never meet a boundary. What the vehicle left in the track one lap earlier has decayed
//! long before it comes round again (ballast and pad damping; check with the ring length in the
//! convergence study). The track irregularity is not periodic: it is a function of the absolute
//! travelled position, applied at the contact.
//!
//! # Modes and the fast transform
//! Unit-modal-mass shapes: `Y_0 = 1/√(m L)`, `Y_kc = √(2/(m L))·cos(2πkx/L)`,
//! `Y_ks = √(2/(m L))·sin(2πkx/L)`, `k = 1..K`, with `ω_k² = (EI/m)(2πk/L)⁴`. Because the
//! sleepers are uniformly spaced, the mode shapes sampled at the sleepers form a real DFT matrix
//! (modes above `N/2` alias onto lower bins), so the rail displacement at every sleeper and the
//! modal projection of every pad force are one real FFT each: `O(N log N)` per step instead of
//! `O(N·K)`.
//!
//! Planar convention: one rail, half the axle load per wheel, all support values per rail seat
//! (Zhai's convention, docs/dynamics.md §2.1). `z` positive downward. Gravity acts on the vehicle only:
//! track displacements are measured from the unloaded track.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

use crate::lanes::{F, LANES, splat};
use crate::{Error, Result};

const ZHAI2004: &str = "Zhai, Wang & Lin (2004) J. Sound Vib. 270:673-683, Table 1, per rail seat (docs/dynamics.md §2.1) [C]";
const CN60: &str = "Chinese 60 kg/m rail (docs/dynamics.md §2.1) [C2]";

crate::param_table! {
    /// Parameters of the ballasted track, SI, per rail seat (`[track]`).
    ///
    /// Defaults: CN60 rail and Zhai, Wang & Lin (2004) Table 1 (docs/dynamics.md §2.1).
    pub struct TrackParams {
        /// Rail Young's modulus E
        rail_youngs_modulus_pa: f64 = 2.059e11 => "rail_youngs_modulus_pa" via "crate::params::units::si" ["Pa"]
            (> 1e9, <= 1e13) CN60;
        /// Rail second moment of area I
        rail_second_moment_m4: f64 = 3.217e-5 => "rail_second_moment_m4" via "crate::params::units::si" ["m^4"]
            (> 1e-7, <= 1e-3) CN60;
        /// Rail mass per metre m_r
        rail_mass_kg_m: f64 = 60.64 => "rail_mass_kg_m" via "crate::params::units::si" ["kg/m"]
            (> 1.0, <= 1000.0) CN60;
        /// Modal damping ratio of the rail bending modes
        rail_modal_damping_ratio: f64 = 0.0 => "rail_modal_damping_ratio" via "crate::params::units::si" ["-"]
            (>= 0.0, <= 0.5) "Zhai's model has none (docs/dynamics.md §2.2)";
        /// Shortest rail mode wavelength kept (sets the number of modes K = floor(L/lambda_min))
        rail_min_wavelength_m: f64 = 1.09 => "rail_min_wavelength_m" via "crate::params::units::si" ["m"]
            (> 0.0, <= 1e4) "2 sleeper bays, f_max about 1.75 kHz: converged, docs/convergence.md";
        /// Rail pad stiffness
        pad_stiffness_n_m: f64 = 6.5e7 => "pad_stiffness_n_m" via "crate::params::units::si" ["N/m"]
            (> 1e5, <= 1e11) ZHAI2004;
        /// Rail pad damping
        pad_damping_ns_m: f64 = 7.5e4 => "pad_damping_ns_m" via "crate::params::units::si" ["N*s/m"]
            (>= 0.0, <= 1e8) ZHAI2004;
        /// Half-sleeper mass
        sleeper_mass_kg: f64 = 125.5 => "sleeper_mass_kg" via "crate::params::units::si" ["kg"]
            (> 1.0, <= 1e4) ZHAI2004;
        /// Sleeper spacing
        sleeper_spacing_m: f64 = 0.545 => "sleeper_spacing_m" via "crate::params::units::si" ["m"]
            (> 0.3, <= 1.0) ZHAI2004;
        /// Sleeper bays of the periodic (ring) track; even
        sleeper_count: usize = 128 => "sleeper_count" via "crate::params::units::si" ["-"]
            (>= 8, <= 8192) "estimate: 128 bays = 69.8 m, converged, docs/convergence.md";
        /// Vibrating ballast mass per rail seat
        ballast_mass_kg: f64 = 531.4 => "ballast_mass_kg" via "crate::params::units::si" ["kg"]
            (> 1.0, <= 1e5) ZHAI2004;
        /// Ballast vertical stiffness
        ballast_stiffness_n_m: f64 = 1.3775e8 => "ballast_stiffness_n_m" via "crate::params::units::si" ["N/m"]
            (> 1e5, <= 1e11) ZHAI2004;
        /// Ballast vertical damping
        ballast_damping_ns_m: f64 = 5.88e4 => "ballast_damping_ns_m" via "crate::params::units::si" ["N*s/m"]
            (>= 0.0, <= 1e8) ZHAI2004;
        /// Shear stiffness between adjacent ballast blocks
        ballast_shear_stiffness_n_m: f64 = 7.84e7 => "ballast_shear_stiffness_n_m" via "crate::params::units::si" ["N/m"]
            (>= 0.0, <= 1e11) "Zhai 2004 [M]; 7.8e7 in a public Zhai-model code [C]";
        /// Shear damping between adjacent ballast blocks
        ballast_shear_damping_ns_m: f64 = 8.0e4 => "ballast_shear_damping_ns_m" via "crate::params::units::si" ["N*s/m"]
            (>= 0.0, <= 1e8) "Zhai 2004 [M]; 8e4 in a public Zhai-model code [C]";
        /// Subgrade stiffness
        subgrade_stiffness_n_m: f64 = 7.75e7 => "subgrade_stiffness_n_m" via "crate::params::units::si" ["N/m"]
            (> 1e5, <= 1e11) ZHAI2004;
        /// Subgrade damping
        subgrade_damping_ns_m: f64 = 3.115e4 => "subgrade_damping_ns_m" via "crate::params::units::si" ["N*s/m"]
            (>= 0.0, <= 1e8) ZHAI2004;
    }
}

impl TrackParams {
    /// The parameters themselves (the case's `[track]` table is this struct).
    pub fn to_params(&self) -> TrackParams {
        self.clone()
    }

    /// Length of the periodic track L = N·l_s, m.
    pub fn length_m(&self) -> f64 {
        self.sleeper_count as f64 * self.sleeper_spacing_m
    }

    /// Highest harmonic K kept.
    pub fn harmonic_count(&self) -> usize {
        (self.length_m() / self.rail_min_wavelength_m + 1e-9).floor() as usize
    }

    /// Support stiffness per metre of rail: pad, ballast and subgrade in series divided by the
    /// sleeper spacing, N/m² (the Winkler foundation modulus of the beam-on-elastic-foundation
    /// check).
    pub fn foundation_modulus_n_m2(&self) -> f64 {
        let series = 1.0
            / (1.0 / self.pad_stiffness_n_m
                + 1.0 / self.ballast_stiffness_n_m
                + 1.0 / self.subgrade_stiffness_n_m);
        series / self.sleeper_spacing_m
    }

    /// Rail bending stiffness EI, N·m².
    pub fn bending_stiffness_n_m2(&self) -> f64 {
        self.rail_youngs_modulus_pa * self.rail_second_moment_m4
    }

    /// Checks the parameters; `prefix` is the key path of the track table in the case.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let n = self.sleeper_count;
        if !(8..=8192).contains(&n) || !n.is_multiple_of(2) {
            return Err(Error::invalid(
                format!("{prefix}.sleeper_count"),
                n,
                "allowed: an even count from 8 to 8192 sleeper bays",
            ));
        }
        let k = self.harmonic_count();
        if k < 1 || k > 4 * n {
            return Err(Error::invalid(
                format!("{prefix}.rail_min_wavelength_m"),
                self.rail_min_wavelength_m,
                format!(
                    "allowed: from a quarter of the sleeper spacing {} m up to the track length {} m",
                    0.25 * self.sleeper_spacing_m,
                    self.length_m()
                ),
            ));
        }
        Ok(())
    }
}

/// The periodic ballasted track: state layout, precomputed modal data and FFT plans.
///
/// State block layout (length [`BallastedTrack::dof`]): `[rail modes | sleepers | ballast]`,
/// rail modes ordered `q_0, q_1c, q_1s, q_2c, q_2s, …`.
pub struct BallastedTrack {
    p: TrackParams,
    n: usize,
    harmonics: usize,
    length_m: f64,
    /// Mode-shape amplitude of the k = 0 mode, 1/√(m L), 1/√kg.
    c0: f64,
    /// Mode-shape amplitude of the k ≥ 1 modes, √(2/(m L)), 1/√kg.
    c: f64,
    omega2: Vec<f64>,
    two_zeta_omega: Vec<f64>,
    /// Per harmonic k (index k − 1): the DFT bin its sleeper values alias onto, and the sign
    /// s_k of its sine part there (−1 for bins k mod N ≤ N/2, +1 above, 0 at bins 0 and N/2).
    fold: Vec<(usize, f64)>,
    r2c: Arc<dyn RealToComplex<f64>>,
    c2r: Arc<dyn ComplexToReal<f64>>,
    spectrum: Vec<Complex<f64>>,
    real: Vec<f64>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for BallastedTrack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BallastedTrack")
            .field("params", &self.p)
            .field("modes", &self.mode_count())
            .finish()
    }
}

impl BallastedTrack {
    /// Builds the track; validates the parameters first.
    pub fn new(p: TrackParams) -> Result<Self> {
        p.validate("track")?;
        let n = p.sleeper_count;
        let harmonics = p.harmonic_count();
        let length_m = p.length_m();
        let m_l = p.rail_mass_kg_m * length_m;
        let ei_m = p.bending_stiffness_n_m2() / p.rail_mass_kg_m;
        let modes = 1 + 2 * harmonics;
        let mut omega2 = vec![0.0; modes];
        let mut two_zeta_omega = vec![0.0; modes];
        for k in 1..=harmonics {
            let wavenumber = 2.0 * std::f64::consts::PI * k as f64 / length_m;
            let w2 = ei_m * wavenumber.powi(4);
            for idx in [2 * k - 1, 2 * k] {
                omega2[idx] = w2;
                two_zeta_omega[idx] = 2.0 * p.rail_modal_damping_ratio * w2.sqrt();
            }
        }
        let fold = (1..=harmonics)
            .map(|k| {
                let r = k % n;
                if r == 0 || 2 * r == n {
                    (r, 0.0)
                } else if 2 * r < n {
                    (r, -1.0)
                } else {
                    (n - r, 1.0)
                }
            })
            .collect();
        let mut planner = RealFftPlanner::<f64>::new();
        let r2c = planner.plan_fft_forward(n);
        let c2r = planner.plan_fft_inverse(n);
        let scratch_len = r2c.get_scratch_len().max(c2r.get_scratch_len());
        Ok(BallastedTrack {
            n,
            harmonics,
            length_m,
            c0: 1.0 / m_l.sqrt(),
            c: (2.0 / m_l).sqrt(),
            omega2,
            two_zeta_omega,
            fold,
            spectrum: vec![Complex::new(0.0, 0.0); n / 2 + 1],
            real: vec![0.0; n],
            scratch: vec![Complex::new(0.0, 0.0); scratch_len],
            r2c,
            c2r,
            p,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &TrackParams {
        &self.p
    }

    /// Number of rail modes 1 + 2K.
    pub fn mode_count(&self) -> usize {
        1 + 2 * self.harmonics
    }

    /// Number of sleepers N.
    pub fn sleeper_count(&self) -> usize {
        self.n
    }

    /// Length of the periodic track, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// Number of DOFs of the track block.
    pub fn dof(&self) -> usize {
        self.mode_count() + 2 * self.n
    }

    /// Range of the sleeper DOFs inside the track block.
    pub fn sleeper_range(&self) -> std::ops::Range<usize> {
        self.mode_count()..self.mode_count() + self.n
    }

    /// Range of the ballast DOFs inside the track block.
    pub fn ballast_range(&self) -> std::ops::Range<usize> {
        self.mode_count() + self.n..self.dof()
    }

    /// Highest rail modal natural frequency, Hz (for the time-step check).
    pub fn max_rail_frequency_hz(&self) -> f64 {
        self.omega2.iter().fold(0.0_f64, |a, &b| a.max(b)).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// Writes the unit-modal-mass shape values `Y_k(x)` of every rail mode at position `x_m`
    /// (any real position; the track is periodic) into `shape` (length [`Self::mode_count`]).
    pub fn mode_shapes_at(&self, x_m: f64, shape: &mut [f64]) {
        let theta = 2.0 * std::f64::consts::PI * x_m.rem_euclid(self.length_m) / self.length_m;
        // e^{ikθ} by the recurrence e^{ikθ} = e^{i(k−1)θ}·e^{iθ} (one sin and one cos per call),
        // re-anchored on the direct value every 64 modes against drift of the recurrence. The
        // products are written out in the order of `Complex`'s `*`: same bits as before.
        let (step_re, step_im) = (theta.cos(), theta.sin());
        let (mut re, mut im) = (1.0_f64, 0.0_f64);
        let c = self.c;
        let (head, pairs) = shape[..1 + 2 * self.harmonics].split_at_mut(1);
        head[0] = self.c0;
        for (k0, pair) in pairs.chunks_exact_mut(2).enumerate() {
            let k = k0 + 1;
            (re, im) = (re * step_re - im * step_im, re * step_im + im * step_re);
            if k % 64 == 0 {
                let a = theta * k as f64;
                (re, im) = (a.cos(), a.sin());
            }
            pair[0] = c * re;
            pair[1] = c * im;
        }
    }

    /// The mode shapes of [`Self::mode_shapes_at`] at up to four positions at once (one per
    /// lane, e.g. the wheels of a vehicle; `shapes[m]` holds mode m at the four positions, length
    /// [`Self::mode_count`]) and the rail displacement Σ_m Y_m q_m at each (m).
    ///
    /// Lane l gives the bits of `mode_shapes_at(x_m[l])` and of [`Self::rail_at`] on them: the
    /// same operations in the same order, so the wheels' latency-bound recurrences and sums run
    /// side by side instead of one after another.
    /// Only the first `active` lanes are positions of their own: the others repeat the last of
    /// them, so their sines and cosines are copied rather than computed.
    pub(crate) fn shapes_and_rail_at(
        &self,
        x_m: [f64; LANES],
        active: usize,
        q: &[f64],
        shapes: &mut [F],
    ) -> [f64; LANES] {
        shapes_and_rail_kernel(self, x_m, active.clamp(1, LANES), q, shapes)
    }

    /// Adds the vertical point forces `forces_n` (N, positive downward on the rail; one per lane
    /// of `shapes`, from [`Self::shapes_and_rail_at`]) to the modal accelerations `a_modes`, lane
    /// after lane: the bits of [`Self::add_point_force`] called for lane 0, then 1, ….
    pub(crate) fn add_point_forces(
        shapes: &[F],
        forces_n: [f64; LANES],
        lanes: usize,
        a_modes: &mut [f64],
    ) {
        let f = F(forces_n);
        for (a, y) in a_modes.iter_mut().zip(shapes) {
            let p = f * *y;
            for l in 0..lanes {
                *a += p.0[l];
            }
        }
    }

    /// Adds the track's internal forces (rail bending, pads, sleepers, ballast, subgrade) as
    /// accelerations of the track block; `x`, `v`, `a` are the track block of the state.
    /// Wheel forces are added by the caller with [`Self::add_point_force`].
    pub fn accelerations(&mut self, x: &[f64], v: &[f64], a: &mut [f64]) {
        accelerations_kernel(self, x, v, a);
    }

    /// Coordinate of the uniform (k = 0) rail mode that displaces the whole rail by `z_m` (m).
    pub fn uniform_mode_coordinate(&self, z_m: f64) -> f64 {
        z_m / self.c0
    }

    /// Adds a vertical point force `force_n` (N, positive downward on the rail) acting at the
    /// position whose mode shapes are `shape`, to the modal accelerations `a_modes`.
    pub fn add_point_force(shape: &[f64], force_n: f64, a_modes: &mut [f64]) {
        for (a, y) in a_modes.iter_mut().zip(shape) {
            *a += force_n * y;
        }
    }

    /// Rail displacement (m) or velocity (m/s) at the position of `shape` from the modal
    /// coordinates `q` (or their rates).
    pub fn rail_at(shape: &[f64], q: &[f64]) -> f64 {
        shape.iter().zip(q).map(|(y, q)| y * q).sum()
    }

    /// Rail displacement at sleeper `i` from the modal coordinates (direct sum; for tests and
    /// outputs, not the hot loop), m.
    pub fn rail_at_sleeper(&self, i: usize, q: &[f64]) -> f64 {
        let mut shape = vec![0.0; self.mode_count()];
        self.mode_shapes_at(i as f64 * self.p.sleeper_spacing_m, &mut shape);
        Self::rail_at(&shape, q)
    }
}

/// [`BallastedTrack::shapes_and_rail_at`]; compiled for baseline x86-64 and for AVX2 and
/// AVX-512, chosen at run time (the same bits on each: no fused multiply–adds).
#[cfg_attr(
    not(feature = "baseline-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2"))
)]
fn shapes_and_rail_kernel(
    t: &BallastedTrack,
    x_m: [f64; LANES],
    active: usize,
    q: &[f64],
    shapes: &mut [F],
) -> [f64; LANES] {
    let modes = t.mode_count();
    let (shapes, q) = (&mut shapes[..modes], &q[..modes]);
    let mut theta = [0.0; LANES];
    let (mut step_re, mut step_im) = ([0.0; LANES], [0.0; LANES]);
    for l in 0..active {
        theta[l] = 2.0 * std::f64::consts::PI * x_m[l].rem_euclid(t.length_m) / t.length_m;
        (step_re[l], step_im[l]) = (theta[l].cos(), theta[l].sin());
    }
    for l in active..LANES {
        (theta[l], step_re[l], step_im[l]) = (theta[l - 1], step_re[l - 1], step_im[l - 1]);
    }
    let (step_re, step_im, c) = (F(step_re), F(step_im), splat(t.c));
    let (mut re, mut im) = (splat(1.0), splat(0.0));
    shapes[0] = splat(t.c0);
    // Iterator sums of f64 start from −0.0.
    let mut rail = splat(-0.0) + shapes[0] * splat(q[0]);
    let (pairs, q_pairs) = (&mut shapes[1..], &q[1..]);
    for (k0, (pair, qp)) in pairs
        .chunks_exact_mut(2)
        .zip(q_pairs.chunks_exact(2))
        .enumerate()
    {
        let k = k0 + 1;
        (re, im) = (re * step_re - im * step_im, re * step_im + im * step_re);
        if k % 64 == 0 {
            for l in 0..active {
                let a = theta[l] * k as f64;
                (re.0[l], im.0[l]) = (a.cos(), a.sin());
            }
            for l in active..LANES {
                (re.0[l], im.0[l]) = (re.0[l - 1], im.0[l - 1]);
            }
        }
        pair[0] = c * re;
        pair[1] = c * im;
        rail = rail + pair[0] * splat(qp[0]);
        rail = rail + pair[1] * splat(qp[1]);
    }
    rail.to_array()
}

/// [`BallastedTrack::accelerations`]; multiversioned as [`shapes_and_rail_kernel`].
#[cfg_attr(
    not(feature = "baseline-kernels"),
    multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2"))
)]
fn accelerations_kernel(t: &mut BallastedTrack, x: &[f64], v: &[f64], a: &mut [f64]) {
    let modes = t.mode_count();
    let n = t.n;
    let (kp, cp) = (t.p.pad_stiffness_n_m, t.p.pad_damping_ns_m);
    let (q, zs, zb) = (&x[..modes], &x[modes..modes + n], &x[modes + n..]);
    let (qd, vs, vb) = (&v[..modes], &v[modes..modes + n], &v[modes + n..]);

    // 1. kp·z_r + cp·ż_r at every sleeper by one inverse real FFT of the folded modes.
    for s in t.spectrum.iter_mut() {
        *s = Complex::new(0.0, 0.0);
    }
    t.spectrum[0].re = t.c0 * (kp * q[0] + cp * qd[0]);
    // Bins 0 and N/2 take the cosine part at full weight, the others at half weight.
    let (c, half_c) = (t.c, 0.5 * t.c);
    // The pad-force terms of harmonic k + 1 in its bin (`sign` as in `fold`).
    #[inline(always)]
    fn to_bin(
        [kp, cp, c, half_c]: [f64; 4],
        q: &[f64],
        qd: &[f64],
        k: usize,
        sign: f64,
    ) -> (f64, f64) {
        let (ic, is) = (2 * k + 1, 2 * k + 2);
        let uc = kp * q[ic] + cp * qd[ic];
        let us = kp * q[is] + cp * qd[is];
        let wc = if sign == 0.0 { c } else { half_c };
        (wc * uc, half_c * sign * us)
    }
    let weights = [kp, cp, c, half_c];
    if t.harmonics <= n / 2 {
        // No two modes share a bin (harmonic k is bin k): plain stores, which vectorise,
        // of the same sums (each bin starts from zero).
        for (k, (bin, &(_, sign))) in t.spectrum[1..=t.harmonics]
            .iter_mut()
            .zip(&t.fold)
            .enumerate()
        {
            let (re, im) = to_bin(weights, q, qd, k, sign);
            *bin = Complex::new(0.0 + re, 0.0 + im);
        }
    } else {
        for (k, &(bin, sign)) in t.fold.iter().enumerate() {
            let (re, im) = to_bin(weights, q, qd, k, sign);
            t.spectrum[bin].re += re;
            t.spectrum[bin].im += im;
        }
    }
    t.spectrum[0].im = 0.0;
    t.spectrum[n / 2].im = 0.0;
    // The imaginary parts of the first and last bins are zero, so this cannot fail.
    let _ = t
        .c2r
        .process_with_scratch(&mut t.spectrum, &mut t.real, &mut t.scratch);

    // 2. Pad forces F_i (N, positive pushing the sleeper down) overwrite `real`.
    for i in 0..n {
        t.real[i] -= kp * zs[i] + cp * vs[i];
    }

    // 3. Sleepers and ballast.
    let (ms, mb) = (t.p.sleeper_mass_kg, t.p.ballast_mass_kg);
    let (kb, cb) = (t.p.ballast_stiffness_n_m, t.p.ballast_damping_ns_m);
    let (kw, cw) = (
        t.p.ballast_shear_stiffness_n_m,
        t.p.ballast_shear_damping_ns_m,
    );
    let (kf, cf) = (t.p.subgrade_stiffness_n_m, t.p.subgrade_damping_ns_m);
    let (a_modes, rest) = a.split_at_mut(modes);
    let (a_s, a_b) = rest.split_at_mut(n);
    let (pad, zs, vs, zb, vb) = (&t.real[..n], &zs[..n], &vs[..n], &zb[..n], &vb[..n]);
    let (a_s, a_b) = (&mut a_s[..n], &mut a_b[..n]);
    // Sleeper i and its ballast block, whose shear neighbours are `prev` and `next`.
    #[inline(always)]
    fn block(
        [kb, cb, kw, cw, kf, cf, ms, mb]: [f64; 8],
        [pad, zs, vs, zb, vb]: [f64; 5],
        [zb_prev, zb_next, vb_prev, vb_next]: [f64; 4],
    ) -> (f64, f64) {
        let ballast = kb * (zs - zb) + cb * (vs - vb);
        let shear = kw * (2.0 * zb - zb_prev - zb_next) + cw * (2.0 * vb - vb_prev - vb_next);
        (
            (pad - ballast) / ms,
            (ballast - kf * zb - cf * vb - shear) / mb,
        )
    }
    let k = [kb, cb, kw, cw, kf, cf, ms, mb];
    // The ring's two ends apart, so the interior loop has no wrap-around.
    (a_s[0], a_b[0]) = block(
        k,
        [pad[0], zs[0], vs[0], zb[0], vb[0]],
        [zb[n - 1], zb[1], vb[n - 1], vb[1]],
    );
    for i in 1..n - 1 {
        (a_s[i], a_b[i]) = block(
            k,
            [pad[i], zs[i], vs[i], zb[i], vb[i]],
            [zb[i - 1], zb[i + 1], vb[i - 1], vb[i + 1]],
        );
    }
    (a_s[n - 1], a_b[n - 1]) = block(
        k,
        [pad[n - 1], zs[n - 1], vs[n - 1], zb[n - 1], vb[n - 1]],
        [zb[n - 2], zb[0], vb[n - 2], vb[0]],
    );

    // 4. Modal projection of the pad forces by one forward real FFT.
    let _ = t
        .r2c
        .process_with_scratch(&mut t.real, &mut t.spectrum, &mut t.scratch);
    a_modes[0] = -t.c0 * t.spectrum[0].re;
    for (k, &(bin, sign)) in t.fold.iter().enumerate() {
        let (ic, is) = (2 * k + 1, 2 * k + 2);
        let Complex { re: cos_sum, im } = t.spectrum[bin];
        let sin_sum = sign * im;
        a_modes[ic] = -c * cos_sum - t.omega2[ic] * q[ic] - t.two_zeta_omega[ic] * qd[ic];
        a_modes[is] = -c * sin_sum - t.omega2[is] * q[is] - t.two_zeta_omega[is] * qd[is];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The trigonometric recurrence of `mode_shapes_at` against the direct evaluation
    /// √(2/(mL))·cos(2πkx/L), √(2/(mL))·sin(2πkx/L) (the closed-form Fourier shapes of the module
    /// docs), every mode of the default track and of a finer one (257 harmonics, past several
    /// re-anchorings), at positions on and off the sleepers and beyond one lap: relative to the
    /// amplitude, 1e-12.
    #[test]
    fn mode_shape_recurrence_matches_direct_evaluation() {
        for min_wavelength in [TrackParams::default().rail_min_wavelength_m, 0.271] {
            let t = BallastedTrack::new(TrackParams {
                rail_min_wavelength_m: min_wavelength,
                ..TrackParams::default()
            })
            .unwrap();
            let mut shape = vec![0.0; t.mode_count()];
            let l = t.length_m();
            let mut worst = 0.0_f64;
            for &x in &[0.0, 0.3, 12.345_678, 0.5 * l, l - 1e-9, 3.7 * l, -5.2] {
                t.mode_shapes_at(x, &mut shape);
                assert_eq!(shape[0], t.c0);
                let theta = 2.0 * std::f64::consts::PI * x.rem_euclid(l) / l;
                for k in 1..=t.harmonics {
                    let a = theta * k as f64;
                    worst = worst
                        .max((shape[2 * k - 1] - t.c * a.cos()).abs() / t.c)
                        .max((shape[2 * k] - t.c * a.sin()).abs() / t.c);
                }
            }
            assert!(t.harmonics >= 64, "the re-anchoring must be exercised");
            assert!(worst < 1e-12, "largest deviation {worst:e}");
        }
    }

    /// The four-lane shapes, rail displacements and point forces give the bits of the scalar
    /// `mode_shapes_at`, `rail_at` and `add_point_force` (wheel after wheel), on the default
    /// track and a finer one (past the re-anchoring), positions on and off the sleepers,
    /// negative and beyond one lap.
    #[test]
    fn lanes_give_the_scalar_bits() {
        for min_wavelength in [TrackParams::default().rail_min_wavelength_m, 0.271] {
            let t = BallastedTrack::new(TrackParams {
                rail_min_wavelength_m: min_wavelength,
                ..TrackParams::default()
            })
            .unwrap();
            let modes = t.mode_count();
            let l = t.length_m();
            let q: Vec<f64> = (0..modes)
                .map(|m| ((m * 7919 % 113) as f64 - 56.0) * 1.3e-6)
                .collect();
            let positions = [
                [0.0, 0.3, 12.345_678, 0.5 * l],
                [l - 1e-9, 3.7 * l, -5.2, 41.0],
            ];
            let forces = [1.1e5, -3.0e4, 0.0, 7.7e4];
            let mut shapes = vec![splat(0.0); modes];
            let mut scalar = vec![0.0; modes];
            for x in positions {
                let rails = t.shapes_and_rail_at(x, LANES, &q, &mut shapes);
                // Fewer active lanes: those lanes keep their bits.
                let mut fewer = vec![splat(0.0); modes];
                for active in 1..LANES {
                    let mut padded = x;
                    for l in active..LANES {
                        padded[l] = x[active - 1];
                    }
                    let r = t.shapes_and_rail_at(padded, active, &q, &mut fewer);
                    for lane in 0..active {
                        assert_eq!(r[lane].to_bits(), rails[lane].to_bits());
                        assert!(
                            (0..modes)
                                .all(|m| fewer[m].0[lane].to_bits() == shapes[m].0[lane].to_bits())
                        );
                    }
                }
                for lane in 0..LANES {
                    t.mode_shapes_at(x[lane], &mut scalar);
                    let rail = BallastedTrack::rail_at(&scalar, &q);
                    assert_eq!(rails[lane].to_bits(), rail.to_bits(), "x {}", x[lane]);
                    for m in 0..modes {
                        assert_eq!(shapes[m].0[lane].to_bits(), scalar[m].to_bits());
                    }
                }
                for wheels in 1..=LANES {
                    let (mut a_lanes, mut a_scalar) = (q.clone(), q.clone());
                    BallastedTrack::add_point_forces(&shapes, forces, wheels, &mut a_lanes);
                    for lane in 0..wheels {
                        t.mode_shapes_at(x[lane], &mut scalar);
                        BallastedTrack::add_point_force(&scalar, forces[lane], &mut a_scalar);
                    }
                    assert!(
                        a_lanes
                            .iter()
                            .zip(&a_scalar)
                            .all(|(a, b)| a.to_bits() == b.to_bits())
                    );
                }
            }
        }
    }

    /// The FFT path must equal the direct modal sums, including aliased modes above N/2.
    #[test]
    fn fft_projection_matches_direct_sums() {
        let p = TrackParams {
            sleeper_count: 16,
            rail_min_wavelength_m: 0.6,
            pad_damping_ns_m: 0.0,
            ballast_shear_stiffness_n_m: 0.0,
            ..TrackParams::default()
        };
        let mut t = BallastedTrack::new(p.clone()).unwrap();
        let modes = t.mode_count();
        assert!(t.harmonics > 8, "aliased modes must be exercised");
        let n = t.sleeper_count();
        let mut x = vec![0.0; t.dof()];
        for (i, xi) in x.iter_mut().enumerate().take(modes) {
            *xi = ((i * 7 + 3) % 11) as f64 * 1e-4 - 5e-4;
        }
        let v = vec![0.0; t.dof()];
        let mut a = vec![0.0; t.dof()];
        t.accelerations(&x, &v, &mut a);
        // Direct: pad forces F_i = kp·z_r(x_i) (sleepers at rest), modal force −Σ F_i Y_k(x_i).
        let mut shape = vec![0.0; modes];
        let mut direct = vec![0.0; modes];
        for i in 0..n {
            t.mode_shapes_at(i as f64 * p.sleeper_spacing_m, &mut shape);
            let f = p.pad_stiffness_n_m * BallastedTrack::rail_at(&shape, &x[..modes]);
            for k in 0..modes {
                direct[k] -= f * shape[k];
            }
            let sleeper_acc = f / p.sleeper_mass_kg;
            assert!((a[modes + i] - sleeper_acc).abs() < 1e-9 * sleeper_acc.abs().max(1.0));
        }
        for k in 0..modes {
            let expected = direct[k] - t.omega2[k] * x[k];
            assert!(
                (a[k] - expected).abs() < 1e-9 * expected.abs().max(1.0),
                "mode {k}: {} vs {expected}",
                a[k]
            );
        }
    }
}
