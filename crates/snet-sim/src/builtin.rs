//! snet's own behaviours, listed once ([`Registry::builtin`]), and the scenario entry points
//! that validate against them ([`Scenario::from_toml`], [`Scenario::validate`]). This module
//! sits above every behaviour module (it names them all) and below the loop; the registry's
//! declaration types ([`crate::registry`]) sit below the behaviours.

use crate::registry::Registry;
use crate::scenario::{Scenario, ScenarioError, ScenarioIssue};

impl Registry {
    /// snet's own behaviours.
    #[must_use]
    pub fn builtin() -> Self {
        let mut r = Registry::empty();
        for d in [
            crate::onboard::ONBOARD_DECL,
            crate::onboard::TO_HOME_DECL,
            crate::onboard::GO_TO_SOURCE_DECL,
            crate::snet_hop::TO_SOURCE_DECL,
            crate::snet_hop::GRADIENT_DECL,
            crate::snet_hop::CLIQUE_POINT_DECL,
            crate::snet_hop::FOLLOW_PATH_DECL,
            crate::surround::SURROUND_SNET_DECL,
            crate::surround::SURROUND_ONBOARD_DECL,
            crate::shuttle::onboard::BACK_AND_FORTH_ONBOARD_DECL,
            crate::shuttle::snet::BACK_AND_FORTH_SNET_DECL,
        ] {
            // The built-in names are distinct and well-formed (tested).
            let _ = r.register(d);
        }
        r
    }
}

impl Scenario {
    /// Parses and validates `text` against snet's own behaviours; `file` names it in every
    /// message.
    pub fn from_toml(file: &str, text: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_with(file, text, &Registry::builtin())
    }

    /// Every problem of the scenario against snet's own behaviours (empty when it is valid).
    #[must_use]
    pub fn validate(&self) -> Vec<ScenarioIssue> {
        self.validate_with(&Registry::builtin())
    }
}
