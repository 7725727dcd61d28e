//! Shared by the system tests (window, browser): reading a screenshot and checking that it
//! shows the scene.

#![allow(dead_code)]

use image::RgbaImage;
use snet_viewer::palette;
use snet_viewer::scene::Rgba;
use std::path::Path;

/// Pixels of `img` within `tol` (per channel) of `c` (alpha ignored).
pub fn count_near(img: &RgbaImage, c: Rgba, tol: u8) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|k| p.0[k].abs_diff(c[k]) <= tol))
        .count()
}

/// `fg` with alpha blended over an opaque `bg`, in sRGB (as the GPU's blend of sRGB-encoded
/// values in a non-sRGB target; in an sRGB target the blend is in linear light and differs
/// by a few levels, within the tolerances used).
pub fn over(fg: Rgba, bg: Rgba) -> Rgba {
    let a = f64::from(fg[3]) / 255.0;
    let mix = |f: u8, b: u8| (a * f64::from(f) + (1.0 - a) * f64::from(b)).round() as u8;
    [mix(fg[0], bg[0]), mix(fg[1], bg[1]), mix(fg[2], bg[2]), 255]
}

/// The checks of a screenshot of a running §5.1 S-Net scenario: the background fills much of
/// it, the s-elements show at least `cliques` different s-clique colours, the source shows.
/// Returns a description of what was found, or what is missing.
pub fn shows_the_scene(path: &Path, cliques: usize) -> Result<String, String> {
    let img = image::open(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .to_rgba8();
    let total = (img.width() * img.height()) as usize;
    let background = count_near(&img, palette::BACKGROUND, 3);
    let source = count_near(&img, over(palette::SOURCE, palette::BACKGROUND), 12)
        + count_near(&img, palette::SOURCE, 12);
    let colours: Vec<usize> = (0..12u32)
        .map(|k| count_near(&img, palette::category(k), 6))
        .collect();
    let shown = colours.iter().filter(|&&n| n >= 20).count();
    let found = format!(
        "{}×{}: background {background} px, source {source} px, s-clique colours with ≥ 20 px: {shown} ({colours:?})",
        img.width(),
        img.height()
    );
    if background * 5 < total {
        return Err(format!("the background covers under 20 %: {found}"));
    }
    if source < 20 {
        return Err(format!("no source: {found}"));
    }
    if shown < cliques {
        return Err(format!("fewer than {cliques} s-clique colours: {found}"));
    }
    Ok(found)
}
