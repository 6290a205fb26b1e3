//! Static equilibrium of a second-order model by Newton's method with a finite-difference
//! Jacobian and a dense LU factorisation (setup time only, never in the time loop).

use crate::solver::dense_lu;

use crate::solver::SecondOrderModel;
use crate::solver::numerics::NumericsParams;
use crate::{Error, Result};

/// Solves `a(x, v) = 0` for the DOFs marked in `free` at the nominal velocities `v` (zero, or
/// the rolling speeds of wheels and rotors), starting from `x`; the other DOFs keep their
/// values. Returns the number of Newton iterations.
///
/// Plain Newton with backtracking is tried first; a step it cannot shorten into a lower
/// residual it takes anyway, which can land on a neighbouring equilibrium one gear tooth away
/// (the reference results are pinned to the one it finds) or cycle between two states for
/// ever (the locomotive below about 31.5 km/h). If it fails, the solve restarts from `x` with
/// such steps damped instead (Levenberg–Marquardt), which never raises the residual.
pub fn static_equilibrium<M: SecondOrderModel>(
    model: &mut M,
    x: &mut [f64],
    v: &[f64],
    free: &[bool],
    numerics: &NumericsParams,
) -> Result<usize> {
    let start = x.to_vec();
    match newton(model, x, v, free, numerics, false) {
        Ok(iterations) => Ok(iterations),
        Err(_) => {
            x.copy_from_slice(&start);
            newton(model, x, v, free, numerics, true)
        }
    }
}

/// Newton's method on the free DOFs; with `guarded`, a step that cannot lower the residual is
/// damped rather than taken.
fn newton<M: SecondOrderModel>(
    model: &mut M,
    x: &mut [f64],
    v: &[f64],
    free: &[bool],
    numerics: &NumericsParams,
    guarded: bool,
) -> Result<usize> {
    let n = x.len();
    let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
    let m = idx.len();
    let mut a = vec![0.0; n];
    let mut a_pert = vec![0.0; n];
    let norm = |a: &[f64]| idx.iter().map(|&i| a[i] * a[i]).sum::<f64>().sqrt();
    model.accelerations(0.0, x, v, &mut a)?;
    let mut r0 = norm(&a);
    for iteration in 1..=numerics.static_max_iterations {
        // Column-major m × m.
        let mut jac = vec![0.0; m * m];
        for (col, &j) in idx.iter().enumerate() {
            // Not too small: contact laws evaluated with fast exp/ln carry ~1e-7 relative noise.
            let h = 1e-7 * x[j].abs().max(1e-2);
            let saved = x[j];
            x[j] = saved + h;
            model.accelerations(0.0, x, v, &mut a_pert)?;
            x[j] = saved;
            for (row, &i) in idx.iter().enumerate() {
                jac[row + col * m] = (a_pert[i] - a[i]) / h;
            }
        }
        let rhs: Vec<f64> = idx.iter().map(|&i| -a[i]).collect();
        // Newton step; if the Jacobian is singular (a contact with no stiffness yet), regularise
        // it like Levenberg–Marquardt with a growing diagonal until it solves. Guarded, the same
        // damping is applied when a step cannot lower the residual even when shortened
        // ten-thousandfold (a nearly zero column: at 20 km/h the locomotive's undamped step turns
        // a rotor by 428 rad), rather than taking it.
        let diag = (0..m)
            .map(|k| jac[k + k * m].abs())
            .fold(0.0_f64, f64::max)
            .max(1.0);
        let x0: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
        let mut work = vec![0.0; m * m];
        let mut dx_buf = vec![0.0; m];
        let mut mu = 0.0;
        let (dx, scale) = loop {
            work.copy_from_slice(&jac);
            for k in 0..m {
                work[k + k * m] -= mu * diag;
            }
            dx_buf.copy_from_slice(&rhs);
            let solved = (dense_lu::solve_in_place(&mut work, m, &mut dx_buf)
                && dx_buf.iter().all(|d| d.is_finite()))
            .then_some(&dx_buf);
            let Some(dx) = solved else {
                mu = if mu == 0.0 { 1e-9 } else { mu * 10.0 };
                if mu > 1.0 {
                    return Err(Error::Numerical {
                        time_s: 0.0,
                        what: "the static stiffness matrix is singular".into(),
                        advice: "A body has no static support: check that every mass is \
                                 connected by a spring, and that no wheel or bearing starts out \
                                 of contact"
                            .into(),
                    });
                }
                continue;
            };
            // Backtracking: halve the step until the residual falls.
            let mut scale = 1.0;
            let lowered = loop {
                for (k, &i) in idx.iter().enumerate() {
                    x[i] = x0[k] + scale * dx[k];
                }
                // A trial state the model refuses (a contact pressed past its guard by a long
                // Newton step) is a step to shorten, not a failure of the case.
                let r = match model.accelerations(0.0, x, v, &mut a) {
                    Ok(()) => norm(&a),
                    Err(e) if scale < 1e-4 && (mu >= 1.0 || !guarded) => return Err(e),
                    Err(_) => f64::INFINITY,
                };
                if r < r0 {
                    r0 = r;
                    break true;
                }
                if scale < 1e-4 {
                    if mu >= 1.0 || !guarded {
                        // Unguarded, or damped as far as it goes: keep the shortest step.
                        r0 = r;
                        break true;
                    }
                    break false;
                }
                scale *= 0.5;
            };
            if lowered {
                break (dx, scale);
            }
            mu = if mu == 0.0 { 1e-9 } else { mu * 10.0 };
        };
        let step = dx.iter().fold(0.0_f64, |m, d| m.max(d.abs())) * scale;
        if step < numerics.static_step_tolerance_m || r0 < numerics.static_residual_tolerance_m_s2 {
            return Ok(iteration);
        }
    }
    // Name the component that is furthest from equilibrium.
    let (worst, residual) = idx
        .iter()
        .map(|&i| (i, a[i].abs()))
        .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best });
    Err(Error::Numerical {
        time_s: 0.0,
        what: format!(
            "the static equilibrium did not converge in {} Newton iterations \
             (numerics.static_max_iterations); the largest remaining residual, {residual:.3e} \
             (m/s² or rad/s²), is at {}",
            numerics.static_max_iterations,
            model.dof_label(worst)
        ),
        advice: "Check the keys named for unphysical values; a smaller time step does not help \
                 (the static solve does not use it)"
            .into(),
    })
}
