//! Shape matching: fitting the pose of a deformed body and the goal positions it springs back to.

mod deformation;
mod fit;
mod pose;
mod rotation_estimator;

pub use deformation::Deformation;
pub(crate) use fit::{FitScratch, fit_pose, goal_bias, write_goals};
pub use pose::Pose;
pub use rotation_estimator::RotationEstimator;
