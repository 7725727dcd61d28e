//! The files shipped with snet and built into the binary: the scenarios of `scenarios/` and the
//! experiment files of `experiments/` (`snet reproduce` runs every one; a test checks that both
//! lists hold every file of their folder, so a file added later is run).

/// `scenarios/path-road.toml`.
pub(crate) const PATH_ROAD: &str = include_str!("../../../scenarios/path-road.toml");
/// `scenarios/path-wall.toml`.
pub(crate) const PATH_WALL: &str = include_str!("../../../scenarios/path-wall.toml");
/// `scenarios/thesis-5.1-onboard.toml`.
pub(crate) const THESIS_5_1_ONBOARD: &str =
    include_str!("../../../scenarios/thesis-5.1-onboard.toml");
/// `scenarios/thesis-5.1-snet.toml`.
pub(crate) const THESIS_5_1_SNET: &str = include_str!("../../../scenarios/thesis-5.1-snet.toml");
/// `scenarios/thesis-5.2-onboard.toml`.
pub(crate) const THESIS_5_2_ONBOARD: &str =
    include_str!("../../../scenarios/thesis-5.2-onboard.toml");
/// `scenarios/thesis-5.2-snet.toml`.
pub(crate) const THESIS_5_2_SNET: &str = include_str!("../../../scenarios/thesis-5.2-snet.toml");
/// `scenarios/thesis-5.2-snet-5.toml`.
pub(crate) const THESIS_5_2_SNET_5: &str =
    include_str!("../../../scenarios/thesis-5.2-snet-5.toml");
/// `scenarios/thesis-5.3-onboard.toml`.
pub(crate) const THESIS_5_3_ONBOARD: &str =
    include_str!("../../../scenarios/thesis-5.3-onboard.toml");
/// `scenarios/thesis-5.3-snet-rd.toml`.
pub(crate) const THESIS_5_3_SNET_RD: &str =
    include_str!("../../../scenarios/thesis-5.3-snet-rd.toml");
/// `scenarios/thesis-5.3-snet.toml`.
pub(crate) const THESIS_5_3_SNET: &str = include_str!("../../../scenarios/thesis-5.3-snet.toml");

/// `scenarios/`: (file name, text).
pub(crate) const SCENARIOS: [(&str, &str); 11] = [
    ("path-road.toml", PATH_ROAD),
    ("path-wall.toml", PATH_WALL),
    (
        "scale-100k.toml",
        include_str!("../../../scenarios/scale-100k.toml"),
    ),
    ("thesis-5.1-onboard.toml", THESIS_5_1_ONBOARD),
    ("thesis-5.1-snet.toml", THESIS_5_1_SNET),
    ("thesis-5.2-onboard.toml", THESIS_5_2_ONBOARD),
    ("thesis-5.2-snet-5.toml", THESIS_5_2_SNET_5),
    ("thesis-5.2-snet.toml", THESIS_5_2_SNET),
    ("thesis-5.3-onboard.toml", THESIS_5_3_ONBOARD),
    ("thesis-5.3-snet-rd.toml", THESIS_5_3_SNET_RD),
    ("thesis-5.3-snet.toml", THESIS_5_3_SNET),
];

/// `experiments/`: (file name, the `snet reproduce` part that runs it, text). The part
/// `radio` is how much of each S-Net result depends on an ideal medium (issue 23); a
/// thesis part (`5.1`, `5.1-sweeps`, `5.2`) its `thesis-*.toml`; `experiments` the rest.
pub(crate) const EXPERIMENTS: [(&str, &str, &str); 6] = [
    (
        "bandwidth-noise.toml",
        "experiments",
        include_str!("../../../experiments/bandwidth-noise.toml"),
    ),
    (
        "radio-medium.toml",
        "radio",
        include_str!("../../../experiments/radio-medium.toml"),
    ),
    (
        "radio-snet.toml",
        "radio",
        include_str!("../../../experiments/radio-snet.toml"),
    ),
    (
        "thesis-5.1-sweeps.toml",
        "5.1-sweeps",
        include_str!("../../../experiments/thesis-5.1-sweeps.toml"),
    ),
    (
        "thesis-5.1.toml",
        "5.1",
        include_str!("../../../experiments/thesis-5.1.toml"),
    ),
    (
        "thesis-5.2.toml",
        "5.2",
        include_str!("../../../experiments/thesis-5.2.toml"),
    ),
];

/// The text of the shipped scenario a shipped experiment names as `../scenarios/NAME`.
pub(crate) fn scenario(path: &std::path::Path) -> Option<&'static str> {
    let mut parts = path.components().map(|c| c.as_os_str().to_string_lossy());
    let (a, b, name) = (parts.next()?, parts.next()?, parts.next()?);
    if a != ".." || b != "scenarios" || parts.next().is_some() {
        return None;
    }
    SCENARIOS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(folder: &str) -> Vec<String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(folder);
        let mut v: Vec<String> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".toml"))
            .collect();
        v.sort();
        v
    }

    /// Every file of `scenarios/` and `experiments/` is built in (and nothing else).
    #[test]
    fn the_lists_hold_every_shipped_file() {
        let listed =
            |l: &[(&str, &str)]| l.iter().map(|(n, _)| (*n).to_string()).collect::<Vec<_>>();
        assert_eq!(listed(&SCENARIOS), names("scenarios"));
        let experiments: Vec<String> = EXPERIMENTS.iter().map(|e| e.0.to_string()).collect();
        assert_eq!(experiments, names("experiments"));
        assert!(
            EXPERIMENTS
                .iter()
                .all(|e| crate::reproduce::PARTS.contains(&e.1))
        );
        assert!(scenario(std::path::Path::new("../scenarios/thesis-5.1-snet.toml")).is_some());
        assert!(scenario(std::path::Path::new("scenarios/thesis-5.1-snet.toml")).is_none());
    }
}
