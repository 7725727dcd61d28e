//! The S-Net robots that drive by the s-cliques' frames (§5 "overview of methodology",
//! §3.1.3): every one is the [`Glide`] — it surveys ("is anybody there"), fixes its position
//! in a clique's local frame over the radio (talk to one) while it drives, maps the clique's
//! target into its odometry by the least-squares fit of those fixes, and steers there on one
//! smooth path. `to-source-snet` goes to the hottest s-element (§4.1, §5.1),
//! `go-to-clique-point` to a point given in one clique's frame (§4.1 "go to a certain
//! location"), `to-source-snet-gradient` up the temperature's local gradient the origins fit
//! (`X1000100`), and `follow-path-snet` down the arrival time `T` the distributed Eikonal
//! gives (§3.3, §4.1 "go along constrained path"), with detours round the obstacles it meets.
//! (Before issue 22's last round the last three were a stop-and-go hop: stop, survey, three
//! fixes with localisation legs and quarter turns, a hop; 1.5–3.1 × their physical limit.)

pub mod glide;
pub mod steer;

pub use glide::Glide;

use crate::layers::Layer;
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault};
use snet_core::ids::SElementId;
use snet_core::math::Point;

/// Growth of the exploration legs (the glide's spirals), m.
pub const EXPLORE: f64 = 0.25;

/// What the glide behaviours need: the service channel (over the s-elements).
const HOP_NEEDS: crate::registry::Requirements = crate::registry::Requirements {
    layers: &[Layer::Service],
    ..crate::registry::Requirements::NONE
};

/// `to-source-snet`: [`Glide`].
pub const TO_SOURCE_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-source-snet",
    summary: "Drive on one smooth path to the hottest s-element, fixing the robot in s-clique frames over the radio while it moves (§3.1.3, §5.1 with the S-Net).",
    params: &[],
    requires: HOP_NEEDS,
    task: crate::limit::Task::Reach(crate::limit::Target::HottestSElement),
    build: |_| Box::new(Glide::new()),
};

/// `to-source-snet-gradient`: [`Glide::down_gradient`].
pub const GRADIENT_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-source-snet-gradient",
    summary: "Drive up the temperature's local gradient that the s-clique origins fit at the robot's place (X1000100), fixing the robot in their frames while it moves, to the hottest s-element (§4.1 with the S-Net).",
    params: &[],
    requires: HOP_NEEDS,
    task: crate::limit::Task::Reach(crate::limit::Target::HottestSElement),
    build: |_| Box::new(Glide::down_gradient()),
};

/// `follow-path-snet`: [`Glide::on_path`] on the s-elements' `−T`.
pub const FOLLOW_PATH_DECL: BehaviourDecl = BehaviourDecl {
    name: "follow-path-snet",
    summary: "Descend the arrival time T that the s-elements compute from the [path] target by the distributed Eikonal over the radio: down its local gradient on one smooth path, with detours round the obstacles it meets (§3.3, §4.1 \"go along constrained path\").",
    params: &[],
    requires: crate::registry::Requirements {
        layers: &[Layer::Service, Layer::Eikonal],
        ..HOP_NEEDS
    },
    task: crate::limit::Task::PathTarget,
    build: |_| Box::new(Glide::on_path()),
};

/// `go-to-clique-point`: [`Glide::to_clique_point`].
pub const CLIQUE_POINT_DECL: BehaviourDecl = BehaviourDecl {
    name: "go-to-clique-point",
    summary: "Go to a point given in an s-clique's local frame (§4.1 \"go to a certain location\"); that origin must answer where the robot starts.",
    params: &[
        ParamDecl {
            integer: true,
            ..ParamDecl::real(
                "origin",
                "id",
                "ID of the s-clique's origin s-element",
                ParamDefault::Required,
                0.0,
                4_294_967_295.0,
            )
        },
        ParamDecl::real(
            "x",
            "m",
            "x of the point in that clique's local frame",
            ParamDefault::Value(0.0),
            -1e6,
            1e6,
        ),
        ParamDecl::real(
            "y",
            "m",
            "y of the point in that clique's local frame",
            ParamDefault::Value(0.0),
            -1e6,
            1e6,
        ),
    ],
    requires: HOP_NEEDS,
    task: crate::limit::Task::CliquePoint {
        origin_param: "origin",
        x_param: "x",
        y_param: "y",
    },
    build: |c| {
        Box::new(Glide::to_clique_point(
            SElementId(c.params.get("origin") as u32),
            Point::new(c.params.get("x"), c.params.get("y")),
        ))
    },
};

/// Surveys in a row without a usable answer after which the robot explores.
pub const SURVEYS: u32 = 3;

/// Changes of clique after which the robot gives up.
pub const MAX_HOPS: u32 = 60;

/// A blocked robot this near its target (m) counts as there: an s-element within the robot's
/// radius of a wall cannot be reached (the glide's detour threshold).
pub const ARRIVAL_CHECK: f64 = 0.25;
