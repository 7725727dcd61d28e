//! The page's HTML controls (`web/index.html`): the menus filled from the lists the desktop
//! panel shows too (shipped scenarios, [`SPEEDS`], [`Layer::ALL`], [`Options::toggles`](crate::scene::build::Options::toggles)),
//! listeners that act on the [`Session`](crate::session::Session), the keys of the desktop
//! viewer, pan by dragging and zoom with the wheel on the canvas, a dropped scenario file; and
//! [`show`], which writes what changed into the page after each frame. A page without some
//! element (an embedding of the canvas alone) runs without that control.

use super::{Page, error};
use crate::palette::{self, Layer};
use crate::scenarios::SHIPPED;
use crate::scene::Rgba;
use crate::session::SPEEDS;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;

/// What the controls show now, so that [`show`] writes the DOM only where it changed.
#[derive(Debug, Default)]
pub(crate) struct Shown {
    clock: Option<String>,
    error: Option<String>,
    playing: Option<bool>,
    speed: Option<usize>,
    layer: Option<Layer>,
    file: Option<String>,
    seed: Option<u64>,
    legend: Vec<(Rgba, String)>,
    /// The layer and the run (file, step) the legend was made for.
    legend_of: Option<(Layer, Option<(String, u64)>)>,
    metrics: Vec<String>,
}

type Shared = Rc<RefCell<Page>>;

fn element(id: &str) -> Option<web_sys::Element> {
    super::document().ok()?.get_element_by_id(id)
}

/// Calls `f` on every `kind` event at `target`, for the page's lifetime.
fn on(
    target: &web_sys::EventTarget,
    kind: &str,
    passive: bool,
    f: impl FnMut(web_sys::Event) + 'static,
) -> Result<(), JsValue> {
    let f = Closure::<dyn FnMut(web_sys::Event)>::new(f);
    let options = web_sys::AddEventListenerOptions::new();
    options.set_passive(passive);
    target.add_event_listener_with_callback_and_add_event_listener_options(
        kind,
        f.as_ref().unchecked_ref(),
        &options,
    )?;
    f.forget();
    Ok(())
}

/// `f(page, element)` at every `kind` event of element `id` (nothing when the page lacks it).
fn on_element(
    page: &Shared,
    id: &str,
    kind: &str,
    mut f: impl FnMut(&mut Page, &web_sys::Element) + 'static,
) -> Result<(), JsValue> {
    let Some(el) = element(id) else {
        return Ok(());
    };
    let page = Rc::clone(page);
    let target = el.clone();
    on(&el, kind, true, move |_| f(&mut page.borrow_mut(), &target))
}

fn select_value(el: &web_sys::Element) -> String {
    el.dyn_ref::<web_sys::HtmlSelectElement>()
        .map(web_sys::HtmlSelectElement::value)
        .unwrap_or_default()
}

/// Fills the `<select>` `id` with `(value, label)` options.
fn fill(id: &str, options: impl IntoIterator<Item = (String, String)>) -> Result<(), JsValue> {
    let Some(select) = element(id) else {
        return Ok(());
    };
    let document = super::document()?;
    for (value, label) in options {
        let o = document.create_element("option")?;
        o.set_attribute("value", &value)?;
        o.set_text_content(Some(&label));
        select.append_child(&o)?;
    }
    Ok(())
}

/// Fills the menus and attaches every listener.
pub(crate) fn wire(page: &Shared) -> Result<(), JsValue> {
    fill(
        "scenario",
        SHIPPED.iter().map(|(n, _)| (n.to_string(), n.to_string())),
    )?;
    fill(
        "speed",
        SPEEDS
            .iter()
            .enumerate()
            .map(|(i, s)| (i.to_string(), format!("×{s}"))),
    )?;
    fill(
        "layer",
        Layer::ALL.map(|l| (l.name().to_string(), l.name().to_string())),
    )?;
    on_element(page, "scenario", "change", |p, el| {
        let name = select_value(el);
        if let Some(text) = crate::scenarios::shipped(&name) {
            p.session.load(&name, text, None);
        }
    })?;
    on_element(page, "speed", "change", |p, el| {
        if let Ok(i) = select_value(el).parse::<usize>() {
            p.session.speed = i.min(SPEEDS.len() - 1);
        }
    })?;
    on_element(page, "layer", "change", |p, el| {
        if let Some(l) = Layer::from_name(&select_value(el)) {
            p.session.options.layer = l;
        }
    })?;
    on_element(page, "restart", "click", |p, _| {
        let typed = element("seed")
            .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
            .and_then(|i| i.value().trim().parse::<u64>().ok());
        match typed {
            Some(seed) => {
                p.session.seed = seed;
                p.session.restart();
            }
            None => p.session.error = Some("seed: not a whole number ≥ 0".to_string()),
        }
    })?;
    on_element(page, "play", "click", |p, _| {
        p.session.playing = !p.session.playing;
    })?;
    on_element(page, "step", "click", |p, _| p.session.single_step())?;
    on_element(page, "fit", "click", |p, _| p.session.camera = None)?;
    toggles(page)?;
    keys(page)?;
    pointer(page)?;
    drops(page)
}

/// One checkbox per [`Options::toggles`] entry in `#toggles`.
fn toggles(page: &Shared) -> Result<(), JsValue> {
    let Some(list) = element("toggles") else {
        return Ok(());
    };
    let document = super::document()?;
    let entries: Vec<(&str, &str, bool)> = page
        .borrow_mut()
        .session
        .options
        .toggles()
        .into_iter()
        .map(|(k, l, on)| (k, l, *on))
        .collect();
    for (key, label, checked) in entries {
        let row = document.create_element("label")?;
        let input = document
            .create_element("input")?
            .dyn_into::<web_sys::HtmlInputElement>()?;
        input.set_type("checkbox");
        input.set_id(&format!("opt-{key}"));
        input.set_checked(checked);
        row.append_child(&input)?;
        row.append_child(&document.create_text_node(&format!(" {label}")))?;
        list.append_child(&row)?;
        let page = Rc::clone(page);
        let target = input.clone();
        on(&input, "change", true, move |_| {
            let mut p = page.borrow_mut();
            if let Some((_, _, on)) = p
                .session
                .options
                .toggles()
                .into_iter()
                .find(|(k, _, _)| *k == key)
            {
                *on = target.checked();
            }
        })?;
    }
    Ok(())
}

/// The desktop viewer's keys: space play/pause, → step, F fit, + and − speed.
fn keys(page: &Shared) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| error("no window"))?;
    let page = Rc::clone(page);
    on(&window, "keydown", false, move |e| {
        let Some(k) = e.dyn_ref::<web_sys::KeyboardEvent>() else {
            return;
        };
        let typing = e
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
            .is_some_and(|t| {
                matches!(
                    t.tag_name().as_str(),
                    "INPUT" | "SELECT" | "TEXTAREA" | "BUTTON"
                )
            });
        if typing || k.ctrl_key() || k.meta_key() || k.alt_key() {
            return;
        }
        let mut p = page.borrow_mut();
        let s = &mut p.session;
        match k.key().as_str() {
            " " => s.playing = !s.playing,
            "ArrowRight" => s.single_step(),
            "f" | "F" => s.camera = None,
            "+" | "=" => s.faster(),
            "-" => s.slower(),
            _ => return,
        }
        e.prevent_default();
    })
}

/// Drag to pan, wheel to zoom about the pointer (CSS pixels times the device pixel ratio are
/// the camera's pixels).
fn pointer(page: &Shared) -> Result<(), JsValue> {
    let canvas = page.borrow().canvas.clone();
    let ratio = || web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let p = Rc::clone(page);
    on(&canvas, "mousemove", true, move |e| {
        let Some(m) = e.dyn_ref::<web_sys::MouseEvent>() else {
            return;
        };
        if m.buttons() & 1 == 0 {
            return;
        }
        let r = ratio();
        let mut p = p.borrow_mut();
        let size = p.size();
        if let Some(c) = p.session.camera_for(size) {
            c.pan([f64::from(m.movement_x()) * r, f64::from(m.movement_y()) * r]);
        }
    })?;
    let p = Rc::clone(page);
    on(&canvas, "wheel", false, move |e| {
        let Some(w) = e.dyn_ref::<web_sys::WheelEvent>() else {
            return;
        };
        e.prevent_default();
        // Lines and pages as ~16 and ~400 pixels.
        let unit = match w.delta_mode() {
            1 => 16.0,
            2 => 400.0,
            _ => 1.0,
        };
        let factor = (-w.delta_y() * unit / 300.0).exp();
        let r = ratio();
        let at = [f64::from(w.offset_x()) * r, f64::from(w.offset_y()) * r];
        let mut p = p.borrow_mut();
        let size = p.size();
        if let Some(c) = p.session.camera_for(size) {
            c.zoom_at(factor, at, size);
        }
    })
}

/// A scenario file dropped on the page is read and loaded.
fn drops(page: &Shared) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or_else(|| error("no window"))?;
    on(&window, "dragover", false, |e| e.prevent_default())?;
    let page = Rc::clone(page);
    on(&window, "drop", false, move |e| {
        e.prevent_default();
        let Some(file) = e
            .dyn_ref::<web_sys::DragEvent>()
            .and_then(web_sys::DragEvent::data_transfer)
            .and_then(|d| d.files())
            .and_then(|f| f.get(0))
        else {
            return;
        };
        let page = Rc::clone(&page);
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.name();
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            let mut p = page.borrow_mut();
            match text.map(|t| t.as_string()) {
                Ok(Some(t)) => p.session.load(&name, &t, None),
                _ => p.session.error = Some(format!("{name}: could not be read as text")),
            }
        });
    })
}

/// Sets the `value` of the `<select>` or `<input>` `id`.
fn set_value(id: &str, value: &str) {
    let Some(el) = element(id) else { return };
    if let Some(s) = el.dyn_ref::<web_sys::HtmlSelectElement>() {
        s.set_value(value);
    } else if let Some(i) = el.dyn_ref::<web_sys::HtmlInputElement>() {
        i.set_value(value);
    }
}

/// Replaces the children of `id` with one row per line, each after a colour swatch if given.
fn rows(id: &str, lines: &[(Option<Rgba>, &str)]) -> Result<(), JsValue> {
    let Some(list) = element(id) else {
        return Ok(());
    };
    let document = super::document()?;
    list.set_text_content(None);
    for (colour, text) in lines {
        let row = document.create_element("div")?;
        if let Some([r, g, b, a]) = colour {
            let swatch = document.create_element("span")?;
            swatch.set_attribute("class", "swatch")?;
            swatch.set_attribute(
                "style",
                &format!(
                    "background: rgba({r}, {g}, {b}, {:.3})",
                    f64::from(*a) / 255.0
                ),
            )?;
            row.append_child(&swatch)?;
        }
        row.append_child(&document.create_text_node(text))?;
        list.append_child(&row)?;
    }
    Ok(())
}

/// Writes what changed since the last frame into the controls (`now`: wall time, s).
pub(crate) fn show(page: &mut Page, now: f64) {
    let s = &mut page.session;
    let shown = &mut page.shown;
    let clock = s.clock();
    if shown.clock != clock {
        super::set_text("clock", clock.as_deref().unwrap_or(""));
        shown.clock = clock;
    }
    if shown.error != s.error {
        super::set_text("error", s.error.as_deref().unwrap_or(""));
        shown.error.clone_from(&s.error);
    }
    if shown.playing != Some(s.playing) {
        super::set_text("play", if s.playing { "pause" } else { "play" });
        shown.playing = Some(s.playing);
    }
    if shown.speed != Some(s.speed) {
        set_value("speed", &s.speed.to_string());
        shown.speed = Some(s.speed);
    }
    if shown.layer != Some(s.options.layer) {
        set_value("layer", s.options.layer.name());
        super::set_text("legend-title", s.options.layer.legend());
        shown.layer = Some(s.options.layer);
    }
    let file = s.player.as_ref().map(|p| p.file().to_string());
    if shown.file != file {
        set_value("scenario", file.as_deref().unwrap_or(""));
        shown.file = file;
    }
    if shown.seed != Some(s.seed) {
        set_value("seed", &s.seed.to_string());
        shown.seed = Some(s.seed);
    }
    // The legend reads every s-element (a scalar layer's range): only when the layer, the
    // run or its step changed.
    let key = (
        s.options.layer,
        s.player
            .as_ref()
            .map(|p| (p.file().to_string(), p.snapshot().step)),
    );
    if shown.legend_of.as_ref() != Some(&key) {
        let legend = palette::legend(s.options.layer, s.player.as_ref().map(|p| p.snapshot()));
        if shown.legend != legend {
            let lines: Vec<_> = legend.iter().map(|(c, t)| (Some(*c), t.as_str())).collect();
            let _ = rows("legend", &lines);
            shown.legend = legend;
        }
        shown.legend_of = Some(key);
    }
    let m = s.metrics(now);
    let mut text: Vec<String> = m.lines.clone();
    text.extend(m.robots.iter().map(|(_, t)| t.clone()));
    if shown.metrics != text {
        let lines: Vec<_> = m
            .lines
            .iter()
            .map(|t| (None, t.as_str()))
            .chain(
                m.robots
                    .iter()
                    .map(|(id, t)| (Some(palette::robot(*id)), t.as_str())),
            )
            .collect();
        let _ = rows("metrics", &lines);
        shown.metrics = text;
    }
}
