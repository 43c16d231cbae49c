//! A learned skill (docs/methods.md §A–§C, §D.1, §G): the versioned model file ([`model`]), the learner
//! that builds it from demonstrations ([`learn`]) and the run-time skill that steps position,
//! orientation and stiffness on one canonical system ([`runtime`]).

pub mod learn;
pub mod model;
pub mod runtime;

pub use learn::{learn, ForcingKind, LearnOptions, OrientationKind, SkillDemo};
pub use model::{
    DiscreteModel, ForcingModel, OrientationModel, ReverseModel, SkillModel, StiffnessModel, SKILL_FORMAT,
    SKILL_VERSION, SKILL_VERSION_MIN,
};
pub use runtime::{ReverseState, Skill, SkillState};

#[cfg(test)]
mod tests;
