//! Gear transmission: involute spur pair geometry, time-varying mesh stiffness (potential-energy
//! method with the Sainsot fillet-foundation term), tooth-profile-deviation load sharing, the
//! ISO 6336-1 stiffness cross-check, and the mesh force element with backlash.
//!
//! Typical use in the time loop: build a [`GearPair`] and its [`MeshStiffness`] table once; each
//! step, look the stiffness up by the pinion angle ([`MeshStiffness::at_pinion_angle`], O(1) and
//! allocation-free) and evaluate [`GearMesh::evaluate`].

pub mod geometry;
pub mod mesh;
pub mod quadrature;
pub mod tvms;

pub use geometry::{GearGeometry, GearPair, GearPairParams};
pub use mesh::{Contact, GearMesh, MeshExcitation, MeshForce, MeshState};
pub use quadrature::GaussLegendre;
pub use tvms::{
    Iso6336Stiffness, LoadSharing, LoadedMeshTable, MeshStiffness, PairStiffness, ProfileDeviation,
    ToothCompliance, TvmsOptions,
};
