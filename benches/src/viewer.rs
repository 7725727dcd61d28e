//! The viewer's frame at scale: one S-Net run of 100 000 s-elements (2.5 per m², range 1 m,
//! reference s-cliques) and 1 000 S-Net robots, and what a frame of the live view costs on the
//! CPU (the snapshot, the scene's instances, their upload) and on the adapter `WGPU_BACKEND`
//! selects (the software one, lavapipe, on these machines).

use crate::timing::{emit, median_seconds, note};
use snet_sim::scenario::{RobotSpec, Scenario, SelementSpec, SourceSpec};
use snet_viewer::camera::Camera;
use snet_viewer::offscreen::Offscreen;
use snet_viewer::scene::build::{Options, SceneBuilder, build};
use snet_viewer::scene::renderer::DRAW_CALLS;
use snet_viewer::trails::Trails;
use std::hint::black_box;
use std::time::Instant;

/// The run: `selements` s-elements and `robots` robots on a square grid (3 m apart).
fn scenario(selements: u32, robots: usize) -> Scenario {
    let side = (f64::from(selements) / 2.5).sqrt();
    let mut s = Scenario::new("viewer-frame", [0.0, 0.0], [side, side], 10.0);
    s.seed = 1;
    s.sources
        .push(SourceSpec::new([0.5 * side, 0.5 * side], 100.0));
    s.selements = Some(SelementSpec::random(selements, 1.0));
    s.radio.range = 1.0;
    let per_row = (robots as f64).sqrt().ceil() as usize;
    let gap = (side - 4.0) / per_row as f64;
    for k in 0..robots {
        let (i, j) = (k % per_row, k / per_row);
        s.robots.push(RobotSpec::new(
            [2.0 + gap * (i as f64 + 0.5), 2.0 + gap * (j as f64 + 0.5)],
            "to-source-snet",
        ));
    }
    s
}

/// [`median_seconds`] of a fallible `f`: its first error, if any run failed.
fn median_ok<E: std::fmt::Display>(
    reps: usize,
    mut f: impl FnMut() -> Result<(), E>,
) -> Result<f64, String> {
    let mut failed = None;
    let t = median_seconds(reps, || {
        if let Err(e) = f() {
            failed.get_or_insert_with(|| e.to_string());
        }
    });
    failed.map_or(Ok(t), Err)
}

/// Prints `snet_viewer_{snapshot,moving,scene,upload,frame}` for the run above at `size` px.
pub fn frame(selements: u32, robots: usize, size: [u32; 2]) -> Result<(), String> {
    let t0 = Instant::now();
    let s = scenario(selements, robots);
    let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
    let mut trails = Trails::new(400);
    for _ in 0..20 {
        sim.step().map_err(|e| e.to_string())?;
        trails.push(&sim.snapshot_moving());
    }
    note(&format!(
        "viewer frame: {selements} s-elements, {robots} robots, built and 20 steps in {:.1} s",
        t0.elapsed().as_secs_f64()
    ));
    let n = selements as usize;
    // The first snapshot of a run makes the view's s-element base; later ones copy it.
    let first = Instant::now();
    black_box(sim.snapshot());
    let first = first.elapsed().as_secs_f64();
    emit("snet_viewer_snapshot_first", n, first);
    let snapshot = median_seconds(21, || {
        black_box(sim.snapshot());
    });
    emit("snet_viewer_snapshot", n, snapshot);
    let moving = median_seconds(21, || {
        black_box(sim.snapshot_moving());
    });
    emit("snet_viewer_moving", n, moving);
    // The window's metrics panel reads these once per frame too.
    let metrics = median_seconds(21, || {
        black_box((sim.run_metrics(), sim.robot_metrics()));
    });
    emit("snet_viewer_metrics", n, metrics);
    let snap = sim.snapshot();
    let opts = Options::default();
    // A window's builder keeps the isotherms while the sources stay (every frame here); a
    // fresh build draws them too.
    let mut builder = SceneBuilder::default();
    let scene_time = median_seconds(21, || {
        black_box(builder.build(&snap, &trails, &snap.messages, &opts));
    });
    emit("snet_viewer_scene", n, scene_time);
    let cold = median_seconds(5, || {
        black_box(build(&snap, &trails, &snap.messages, &opts));
    });
    emit("snet_viewer_scene_fresh", n, cold);
    let scene = build(&snap, &trails, &snap.messages, &opts);
    let mut target = Offscreen::new(size).map_err(|e| e.to_string())?;
    let camera = Camera::fit(snap.world.0, snap.world.1, size);
    let upload = median_ok(21, || {
        target.upload(black_box(&scene), &camera);
        target.flush()
    })?;
    emit("snet_viewer_upload", n, upload);
    let frame = median_ok(11, || target.render(&scene, &camera).map(|_| ()))?;
    emit("snet_viewer_frame", n, frame);
    let cpu = snapshot + scene_time + upload;
    note(&format!(
        "viewer frame {selements} s-elements / {robots} robots: snapshot {:.2} ms (the run's first \
         {:.2} ms; moving parts only {:.3} ms), scene {:.2} ms (fresh, isotherms drawn: {:.2} ms), upload {:.2} ms: \
         CPU {:.2} ms per frame (the window's metrics panel {:.2} ms more); {} discs, {} \
         strokes, {DRAW_CALLS} draw calls; frame {}x{} on {}: {:.1} ms (upload, draw, wait, \
         readback)",
        snapshot * 1e3,
        first * 1e3,
        moving * 1e3,
        scene_time * 1e3,
        cold * 1e3,
        upload * 1e3,
        cpu * 1e3,
        metrics * 1e3,
        scene.discs.len(),
        scene.under.len() + scene.over.len(),
        size[0],
        size[1],
        target.adapter(),
        frame * 1e3
    ));
    Ok(())
}
