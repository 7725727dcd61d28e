//! A claim of `report.md`: what is claimed (a thesis quote or an experiment file's
//! statement), snet's numbers, the verdict and its figure, rendered one way for every part.

use std::fmt::Write as _;

#[derive(Clone)]
pub(crate) struct Claim {
    pub(crate) section: String,
    pub(crate) quote: String,
    pub(crate) numbers: String,
    pub(crate) agrees: bool,
    pub(crate) reason: String,
    pub(crate) figure: String,
}

impl Claim {
    /// The claim as a `report.md` section (`##` heading, quote, numbers, verdict, figure).
    pub(crate) fn markdown(&self) -> String {
        let mut md = String::new();
        let _ = writeln!(
            md,
            "## {}\n\n> {}\n\nsnet: {}.\n\n**Verdict: {}**{}\n\nFigure: [{}]({})\n",
            self.section,
            self.quote,
            self.numbers,
            if self.agrees { "agrees" } else { "differs" },
            if self.reason.is_empty() {
                String::new()
            } else {
                format!(" — {}.", self.reason)
            },
            self.figure,
            self.figure
        );
        md
    }
}
