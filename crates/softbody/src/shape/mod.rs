//! Shape matching: fitting the pose of a deformed body and the goal positions it springs back to.

mod balance;
mod deformation;
mod fit;
mod plasticity;
mod pose;
mod regions;
mod rotation_estimator;

pub(crate) use balance::{BalanceScratch, balance};
pub use deformation::Deformation;
pub use fit::PIN_WEIGHT;
pub(crate) use fit::{
    FitInput, FitScratch, Moments, fit_pose, fits_from_moments_alone, goal_bias, pose_from_moments,
    write_goals,
};
pub use plasticity::Plasticity;
pub use pose::Pose;
pub use regions::RegionLayout;
pub(crate) use regions::Regions;
pub use rotation_estimator::RotationEstimator;
