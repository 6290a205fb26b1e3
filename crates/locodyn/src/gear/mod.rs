//! Gear transmission: involute spur pair geometry, time-varying mesh stiffness (potential-energy
//! method with the Sainsot fillet-foundation term), tooth-profile-deviation load sharing, the
//! ISO 6336-1 stiffness cross-check, and the mesh force element with backlash.
//!
//! Typical use in the time loop: build a [`GearPair`] and its [`MeshStiffness`] table once; each
//! step, look the stiffness up by the pinion angle ([`MeshStiffness::at_pinion_angle`], O(1) and
//! allocation-free) and evaluate [`GearMesh::evaluate`].
//!
//! ```
//! use locodyn::gear::{GearMesh, GearPair, GearPairParams, MeshState, MeshStiffness, TvmsOptions};
//!
//! let pair = GearPair::new(GearPairParams::hxd1c_estimate())?;
//! assert!((pair.contact_ratio - 1.731).abs() < 5e-4);
//! let tvms = MeshStiffness::new(&pair, &TvmsOptions::default())?;
//! // Pinion ahead of and slightly above the axle, 0.1 mm half backlash, 40 kN·s/m damping.
//! let mesh = GearMesh::new(&pair, -0.2, 0.1e-3, 4.0e4)?;
//! let state = MeshState {
//!     pinion_angle_rad: 0.13e-3 / pair.pinion.base_radius_m, // 30 µm past the backlash
//!     ..MeshState::default()
//! };
//! let force = mesh.evaluate(&state, &tvms.excitation_at_pinion_angle(state.pinion_angle_rad));
//! assert!(force.line_force_n > 0.0 && force.gear_torque_nm > 0.0); // traction
//! # Ok::<(), locodyn::Error>(())
//! ```

pub mod calculator;
pub mod geometry;
pub mod mesh;
pub mod params;
pub mod quadrature;
pub mod tvms;

pub use geometry::{GearGeometry, GearPair, GearPairParams};
pub use mesh::{Contact, GearMesh, MeshExcitation, MeshForce, MeshState};
pub use params::GearParams;
pub use quadrature::GaussLegendre;
pub use tvms::{
    Iso6336Stiffness, LoadSharing, LoadedMeshTable, MeshStiffness, PairStiffness, ProfileDeviation,
    ToothCompliance, TvmsOptions,
};
