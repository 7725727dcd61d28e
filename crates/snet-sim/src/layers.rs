//! The S-Net services a behaviour asks for by name ([`Layer`]), and the scenario sections each
//! needs ([`Section`]). A behaviour's declaration lists its layers
//! ([`crate::registry::Requirements::layers`]); validation names a missing section per layer,
//! `snet behaviours` prints them, and the simulation builds exactly the layers its robots ask
//! for ([`crate::assembly::SNetLayer`]). Each layer's construction, period and counters live in
//! its own module (named in [`Layer::summary`]).

use crate::scenario::Scenario;

/// A scenario section a layer (or a behaviour) needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Section {
    /// `[selements]`: the s-elements' layout.
    SElements,
    /// `[path]`: the constrained path's target.
    Path,
    /// `[stripes]`: the stripe width.
    Stripes,
    /// `[home]`: the on-board Home source.
    Home,
}

impl Section {
    /// Its name as a scenario writes it (`[selements]`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::SElements => "[selements]",
            Self::Path => "[path]",
            Self::Stripes => "[stripes]",
            Self::Home => "[home]",
        }
    }

    /// `s` has it.
    #[must_use]
    pub fn present(self, s: &Scenario) -> bool {
        match self {
            Self::SElements => s.selements.is_some(),
            Self::Path => s.path.is_some(),
            Self::Stripes => s.stripes.is_some(),
            Self::Home => s.home.is_some(),
        }
    }
}

/// An S-Net service of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Layer {
    /// The robot service channel: s-elements answer surveys, range requests and fixes over
    /// the radio ([`crate::link`]), from the s-cliques of [`crate::view`] (or the in-loop
    /// formation, [`crate::programs`]).
    Service,
    /// The robot-to-robot channel, the §2.2 cooperation message ([`crate::crew`]).
    Crew,
    /// The distributed Eikonal from `[path]`'s target ([`crate::eikonal_net`]): the service
    /// serves `−T` in place of the readings.
    Eikonal,
    /// Home and the stripe pattern, found by the flood of extremes ([`crate::home_net`],
    /// [`crate::stripes`]); the robots that ask for it start queued at Home.
    Stripes,
}

impl Layer {
    /// Every layer.
    pub const ALL: [Self; 4] = [Self::Service, Self::Crew, Self::Eikonal, Self::Stripes];

    /// Its name in declarations and help.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Service => "service",
            Self::Crew => "crew",
            Self::Eikonal => "eikonal",
            Self::Stripes => "stripes",
        }
    }

    /// The layer of that name.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The scenario sections it needs.
    #[must_use]
    pub const fn sections(self) -> &'static [Section] {
        match self {
            Self::Service => &[Section::SElements],
            Self::Crew => &[],
            Self::Eikonal => &[Section::SElements, Section::Path],
            Self::Stripes => &[Section::SElements, Section::Stripes],
        }
    }

    /// One line: what it is and where it lives.
    #[must_use]
    pub const fn summary(self) -> &'static str {
        match self {
            Self::Service => {
                "robots ask the s-elements over the radio: surveys, ranges, §3.1.3 fixes, readings (`link`)"
            }
            Self::Crew => "robots talk to each other, the §2.2 cooperation message (`crew`)",
            Self::Eikonal => {
                "the s-elements solve the Eikonal from [path]'s target over the radio and serve −T (`eikonal_net`)"
            }
            Self::Stripes => {
                "the s-elements flood extremes to find Home and hold the stripe pattern; robots start at Home (`home_net`, `stripes`)"
            }
        }
    }
}

/// The sections that `layers` and `home` need, each once, in [`Section`] order.
#[must_use]
pub fn sections_of(layers: &[Layer], home: bool) -> Vec<Section> {
    let mut out: Vec<Section> = layers.iter().flat_map(|l| l.sections()).copied().collect();
    if home {
        out.push(Section::Home);
    }
    out.sort();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_sections_are_merged_once() {
        for l in Layer::ALL {
            assert_eq!(Layer::named(l.name()), Some(l));
        }
        assert_eq!(Layer::named("rd"), None);
        assert_eq!(
            sections_of(&[Layer::Stripes, Layer::Service, Layer::Crew], true),
            [Section::SElements, Section::Stripes, Section::Home]
        );
        assert!(sections_of(&[Layer::Crew], false).is_empty());
    }
}
