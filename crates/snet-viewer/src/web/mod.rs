//! The browser page (wasm32): the simulation steps in the page, [`SceneRenderer`] draws it
//! with wgpu straight onto a `<canvas>` (WebGPU, or WebGL2 in the fallback bundle), and
//! the controls are the page's own HTML (`web/index.html`), wired here — no egui, which with
//! its fonts was a third of the old bundle (BENCHMARKS.md, issue 26). The state is the
//! [`Session`] the desktop window drives too.
//!
//! The page writes for scripts and the browser test: `#digest` the golden trajectory digest
//! computed here ([`snet_sim::digest::golden`], at the second frame), `#first-frame` the milliseconds from
//! navigation start to the first frame, `#backend` `webgpu` or `webgl2`, `#status`
//! [`crate::session::Status::line`] of each frame, and `#failure` why it could not start
//! (written by the page's script).
//!
//! Two bundles are built from this module (`scripts/build-web.sh`): `pkg/` with the feature
//! `webgpu` (wgpu's browser backend, a thin layer over the browser's own), and `pkg-gl/` with
//! `webgl` (wgpu-core, its GLES backend and naga translating the shaders) for browsers without
//! WebGPU; the page's script picks one.

mod controls;

use crate::camera::Camera;
use crate::scene::Scene;
use crate::scene::renderer::SceneRenderer;
use crate::session::{Launch, Session};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;

/// The canvas colour while no scenario is loaded.
const EMPTY: crate::scene::Rgba = [240, 240, 240, 255];

fn error(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

fn document() -> Result<web_sys::Document, JsValue> {
    web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| error("no document"))
}

/// Sets the text of element `id` (if the page has it).
fn set_text(id: &str, text: &str) {
    if let Some(el) = document().ok().and_then(|d| d.get_element_by_id(id)) {
        el.set_text_content(Some(text));
    }
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Whether the browser has `navigator.gpu` (a WebGPU instance without it cannot be made).
fn has_webgpu() -> bool {
    web_sys::window().is_some_and(|w| {
        js_sys::Reflect::get(&w.navigator(), &JsValue::from_str("gpu"))
            .is_ok_and(|g| !g.is_undefined() && !g.is_null())
    })
}

/// The GPU side: a surface on the canvas, its device and the scene renderer.
struct Gpu {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    /// The format drawn in (an sRGB view of the canvas's texture where one is possible).
    view_format: wgpu::TextureFormat,
    renderer: SceneRenderer,
}

impl Gpu {
    /// The GPU on `canvas`, and the backend's name (`webgpu` or `webgl2`).
    async fn new(
        canvas: &web_sys::HtmlCanvasElement,
        size: [u32; 2],
    ) -> Result<(Self, &'static str), JsValue> {
        // One backend per bundle, and no probing here (the page's script probed WebGPU to
        // choose the bundle; every adapter request costs time before the first frame).
        let backends = if cfg!(feature = "webgl") {
            wgpu::Backends::GL
        } else if has_webgpu() {
            wgpu::Backends::BROWSER_WEBGPU
        } else {
            return Err(error(
                "this bundle draws with WebGPU, which this browser does not offer (pkg-gl/ is the WebGL2 bundle)",
            ));
        };
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(error)?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::LowPower,
                compatible_surface: Some(&surface),
                ..wgpu::RequestAdapterOptions::default()
            })
            .await
            .map_err(error)?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("snet page"),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                    .using_resolution(adapter.limits()),
                ..wgpu::DeviceDescriptor::default()
            })
            .await
            .map_err(error)?;
        let mut config = surface
            .get_default_config(&adapter, size[0], size[1])
            .ok_or_else(|| error("the canvas's surface does not suit this adapter"))?;
        let webgpu = adapter.get_info().backend == wgpu::Backend::BrowserWebGpu;
        // Blending in linear light as on the desktop: an sRGB format where the canvas offers
        // one, else (WebGPU canvases are plain) an sRGB view of the plain texture; WebGL2
        // without either draws plain and the shaders encode.
        let formats = surface.get_capabilities(&adapter).formats;
        if let Some(f) = formats.iter().find(|f| f.is_srgb()) {
            config.format = *f;
        } else if webgpu {
            config.view_formats = vec![config.format.add_srgb_suffix()];
        }
        surface.configure(&device, &config);
        let view_format = config
            .view_formats
            .first()
            .copied()
            .unwrap_or(config.format);
        let renderer = SceneRenderer::new(&device, view_format);
        let backend = if webgpu { "webgpu" } else { "webgl2" };
        Ok((
            Self {
                surface,
                device,
                queue,
                config,
                view_format,
                renderer,
            },
            backend,
        ))
    }

    fn resize(&mut self, size: [u32; 2]) {
        if [self.config.width, self.config.height] != size {
            self.config.width = size[0];
            self.config.height = size[1];
            self.surface.configure(&self.device, &self.config);
        }
    }

    /// Draws `scene` seen by `camera` (or an empty canvas) and presents it.
    fn draw(&mut self, frame: Option<(&Scene, &Camera)>) {
        let size = [self.config.width, self.config.height];
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                return;
            }
            _ => return,
        };
        let background = frame.map_or(EMPTY, |(s, _)| s.background);
        if let Some((scene, camera)) = frame {
            self.renderer
                .prepare(&self.device, &self.queue, scene, camera, size);
        }
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..wgpu::TextureViewDescriptor::default()
        });
        let encoder = self
            .renderer
            .encode_frame(&self.device, &view, background, frame.is_some());
        self.queue.submit([encoder.finish()]);
        self.queue.present(texture);
    }
}

/// The page: the session, the GPU, the canvas and the frame clock.
pub(crate) struct Page {
    session: Session,
    gpu: Gpu,
    canvas: web_sys::HtmlCanvasElement,
    /// The last frame's time, ms.
    last_ms: Option<f64>,
    /// The first frame was drawn.
    drawn: bool,
    /// What the controls show, to write the DOM only when it changes.
    shown: controls::Shown,
}

/// The canvas's size in device pixels (its CSS box times the device pixel ratio).
fn canvas_size(canvas: &web_sys::HtmlCanvasElement) -> [u32; 2] {
    let ratio = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let px = |css: i32| ((f64::from(css.max(1)) * ratio).round() as u32).max(1);
    [px(canvas.client_width()), px(canvas.client_height())]
}

impl Page {
    /// One animation frame at `now` ms: the run advanced by the real time since the last,
    /// the canvas sized, the scene drawn, the status and controls written.
    fn frame(&mut self, now: f64) {
        let dt = self.last_ms.map_or(0.0, |l| (now - l) / 1000.0);
        self.last_ms = Some(now);
        self.session.advance(dt);
        let size = canvas_size(&self.canvas);
        if [self.canvas.width(), self.canvas.height()] != size {
            self.canvas.set_width(size[0]);
            self.canvas.set_height(size[1]);
        }
        self.gpu.resize(size);
        let camera = self.session.camera_for(size).copied();
        let scene = self.session.scene();
        self.gpu.draw(scene.as_ref().zip(camera.as_ref()));
        self.session.frames += 1;
        if !self.drawn {
            self.drawn = true;
            set_text("first-frame", &format!("{:.0}", now_ms()));
        } else if self.session.frames == 2 {
            // A whole run: after the first frame, so that it does not delay it.
            set_text("digest", &golden_digest());
        }
        set_text("status", &self.session.status().line());
        controls::show(self, now / 1000.0);
    }

    /// The canvas size the camera works in.
    fn size(&self) -> [u32; 2] {
        [self.gpu.config.width, self.gpu.config.height]
    }
}

/// The golden trajectory digest ([`snet_sim::digest::golden`] of the shipped
/// `thesis-5.1-onboard.toml`) as the page shows it: "SIZE 0xDIGEST", or why it failed.
fn golden_digest() -> String {
    let name = "thesis-5.1-onboard.toml";
    let golden = crate::scenarios::shipped(name)
        .ok_or_else(|| format!("{name} is not compiled in"))
        .and_then(|t| snet_sim::scenario::Scenario::from_toml(name, t).map_err(|e| e.to_string()))
        .and_then(|s| snet_sim::digest::golden(&s).map_err(|e| e.to_string()));
    match golden {
        Ok((size, digest)) => format!("{size} {digest:#018x}"),
        Err(e) => format!("failed: {e}"),
    }
}

/// Calls [`Page::frame`] at every animation frame, for the page's lifetime.
fn animate(page: Rc<RefCell<Page>>) -> Result<(), JsValue> {
    type Tick = Closure<dyn FnMut(f64)>;
    let tick: Rc<RefCell<Option<Tick>>> = Rc::new(RefCell::new(None));
    let next = Rc::clone(&tick);
    *tick.borrow_mut() = Some(Closure::new(move |now: f64| {
        page.borrow_mut().frame(now);
        if let (Some(w), Some(t)) = (web_sys::window(), next.borrow().as_ref()) {
            let _ = w.request_animation_frame(t.as_ref().unchecked_ref());
        }
    }));
    let window = web_sys::window().ok_or_else(|| error("no window"))?;
    let t = tick.borrow();
    let t = t.as_ref().ok_or_else(|| error("no frame callback"))?;
    window.request_animation_frame(t.as_ref().unchecked_ref())?;
    Ok(())
}

/// Starts the viewer on the canvas `canvas_id`, playing the shipped scenario `scenario` (see
/// the module's documentation for what the page is told).
#[wasm_bindgen]
pub async fn start(canvas_id: String, scenario: String) -> Result<(), JsValue> {
    let canvas = document()?
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| error(format!("no element #{canvas_id}")))?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    let size = canvas_size(&canvas);
    canvas.set_width(size[0]);
    canvas.set_height(size[1]);
    let (gpu, backend) = Gpu::new(&canvas, size).await?;
    set_text("backend", backend);
    let launch = Launch {
        scenario: crate::scenarios::shipped(&scenario).map(|t| (scenario.clone(), t.to_string())),
        ..Launch::default()
    };
    let mut session = Session::new(&launch);
    if launch.scenario.is_none() {
        session.error = Some(format!("{scenario}: not a shipped scenario"));
    }
    let page = Rc::new(RefCell::new(Page {
        session,
        gpu,
        canvas,
        last_ms: None,
        drawn: false,
        shown: controls::Shown::default(),
    }));
    controls::wire(&page)?;
    animate(page)
}
