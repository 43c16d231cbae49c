//! Why the admittance/FTC stack refused its parameters. (Step and state errors: [`super::StepError`],
//! [`super::state::StateError`].)

use crate::robot::diff_ik::DiffIkError;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A parameter of `stage` ("admittance", "ftc", "funnel", "rbf", "joint command",
    /// "admittance/FTC") is outside its domain; `rule` names the parameters and the domain.
    #[error("{stage}: {rule}")]
    Rule { stage: &'static str, rule: &'static str },
    #[error("wrench_filter_tau = {tau} refused: must be >= 0 and finite (0 = no filter)")]
    WrenchFilterTau { tau: f64 },
    #[error("wrench filter: dt = {dt} refused: must be > 0")]
    WrenchFilterDt { dt: f64 },
    /// The differential IK refused its settings.
    #[error(transparent)]
    Ik(#[from] DiffIkError),
}

impl ConfigError {
    pub(crate) fn rule(stage: &'static str, rule: &'static str) -> Self {
        ConfigError::Rule { stage, rule }
    }
}

/// The FMU and CLI boundary takes the message.
impl From<ConfigError> for String {
    fn from(e: ConfigError) -> String {
        e.to_string()
    }
}
