//! Drawing scenes without a window (native only): [`Offscreen`] renders into an
//! `Rgba8UnormSrgb` texture on any adapter — the software one (lavapipe through
//! `WGPU_BACKEND=vulkan`, llvmpipe through `WGPU_BACKEND=gl`) on a cluster node or over VNC —
//! and reads the pixels back; [`Movie`] writes numbered PNG frames and an animated GIF.
//! `snet render` and the desktop viewer's "save PNG" / "record" use both.

use crate::camera::Camera;
use crate::scene::Scene;
use crate::scene::renderer::SceneRenderer;
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// Why a frame could not be drawn or saved.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No wgpu adapter: no GPU and no software renderer installed.
    #[error(
        "no graphics adapter ({0}); for the software renderer install Mesa's lavapipe \
         (Debian: apt-get install mesa-vulkan-drivers libvulkan1) and set WGPU_BACKEND=vulkan, \
         or use llvmpipe through EGL with WGPU_BACKEND=gl"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter refused a device: {0}")]
    Device(String),
    /// Reading the frame back failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    /// A size of zero or beyond the adapter's limit.
    #[error("frame size {0}×{1}: each side must be 1…{2} pixels")]
    Size(u32, u32, u32),
    /// Writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The format frames are drawn in (sRGB, as PNG stores them).
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// A device, a renderer and a target texture of one size.
pub struct Offscreen {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: SceneRenderer,
    texture: wgpu::Texture,
    readback: wgpu::Buffer,
    size: [u32; 2],
    adapter: String,
}

/// Bytes per row of the readback buffer (wgpu wants multiples of 256).
fn padded_row(width: u32) -> u32 {
    (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

impl Offscreen {
    /// A target of `size` pixels on the adapter `WGPU_BACKEND` selects (any by default).
    pub fn new(size: [u32; 2]) -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::LowPower,
            ..wgpu::RequestAdapterOptions::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let name = format!("{} ({:?})", info.name, info.backend);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("snet offscreen"),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Self::with_device(device, queue, size, name)
    }

    /// A target of `size` pixels on a device the caller has (the desktop viewer's).
    pub fn with_device(
        device: wgpu::Device,
        queue: wgpu::Queue,
        size: [u32; 2],
        adapter: String,
    ) -> Result<Self, RenderError> {
        let max = device.limits().max_texture_dimension_2d;
        if size[0] == 0 || size[1] == 0 || size[0] > max || size[1] > max {
            return Err(RenderError::Size(size[0], size[1], max));
        }
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("snet frame"),
            size: wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("snet readback"),
            size: u64::from(padded_row(size[0])) * u64::from(size[1]),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let renderer = SceneRenderer::new(&device, FORMAT);
        Ok(Self {
            device,
            queue,
            renderer,
            texture,
            readback,
            size,
            adapter,
        })
    }

    /// The adapter's name and backend.
    #[must_use]
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The frame size, px.
    #[must_use]
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Draws `scene` seen by `camera` and returns the pixels.
    pub fn render(&mut self, scene: &Scene, camera: &Camera) -> Result<RgbaImage, RenderError> {
        self.upload(scene, camera);
        self.draw(scene.background)
    }

    /// The CPU half of a frame: `scene`'s instances and `camera`'s uniform written to the
    /// GPU buffers (what a window does every frame before drawing).
    pub fn upload(&mut self, scene: &Scene, camera: &Camera) {
        self.renderer
            .prepare(&self.device, &self.queue, scene, camera, self.size);
    }

    /// Hands the writes of [`Offscreen::upload`] to the adapter and waits until they are done
    /// (a frame's submit does this; a benchmark of the upload alone needs it, or the writes
    /// pile up in staging memory).
    pub fn flush(&self) -> Result<(), RenderError> {
        self.queue.submit([]);
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| RenderError::Readback(e.to_string()))
    }

    /// Draws what [`Offscreen::upload`] wrote on `background`, waits for the adapter and
    /// returns the pixels.
    pub fn draw(&mut self, background: crate::scene::Rgba) -> Result<RgbaImage, RenderError> {
        let view = self
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = self
            .renderer
            .encode_frame(&self.device, &view, background, true);
        let row = padded_row(self.size[0]);
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(self.size[1]),
                },
            },
            wgpu::Extent3d {
                width: self.size[0],
                height: self.size[1],
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity(4 * self.size[0] as usize * self.size[1] as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..self.size[1] as usize {
                let start = y * row as usize;
                pixels.extend_from_slice(&data[start..start + 4 * self.size[0] as usize]);
            }
        }
        self.readback.unmap();
        RgbaImage::from_raw(self.size[0], self.size[1], pixels)
            .ok_or_else(|| RenderError::Readback("frame of the wrong size".into()))
    }
}

/// Saves `image` as PNG at `path`.
pub fn save_png(image: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    image.save(path).map_err(|e| RenderError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A recording: numbered PNG frames `frame-00000.png …` in a folder and, frame by frame, an
/// animated GIF `run.gif` beside them (streamed: frames are not kept in memory).
pub struct Movie {
    dir: PathBuf,
    frames: usize,
    gif: Option<image::codecs::gif::GifEncoder<std::io::BufWriter<std::fs::File>>>,
    delay_ms: u32,
}

impl Movie {
    /// A recording into `dir` (created), the GIF showing each frame `delay_ms`; `gif: false`
    /// writes the PNG frames only.
    pub fn create(dir: &Path, delay_ms: u32, gif: bool) -> Result<Self, RenderError> {
        let io = |path: &Path, e: std::io::Error| RenderError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let gif = if gif {
            let path = dir.join("run.gif");
            let file = std::fs::File::create(&path).map_err(|e| io(&path, e))?;
            let mut enc =
                image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(file), 10);
            enc.set_repeat(image::codecs::gif::Repeat::Infinite)
                .map_err(|e| RenderError::Io {
                    path,
                    message: e.to_string(),
                })?;
            Some(enc)
        } else {
            None
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            frames: 0,
            gif,
            delay_ms,
        })
    }

    /// Adds a frame: `frame-NNNNN.png` and the GIF's next frame.
    pub fn push(&mut self, image: &RgbaImage) -> Result<PathBuf, RenderError> {
        let path = self.dir.join(format!("frame-{:05}.png", self.frames));
        save_png(image, &path)?;
        if let Some(gif) = self.gif.as_mut() {
            let frame = image::Frame::from_parts(
                image.clone(),
                0,
                0,
                image::Delay::from_numer_denom_ms(self.delay_ms, 1),
            );
            gif.encode_frame(frame).map_err(|e| RenderError::Io {
                path: self.dir.join("run.gif"),
                message: e.to_string(),
            })?;
        }
        self.frames += 1;
        Ok(path)
    }

    /// Frames written.
    #[must_use]
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// The folder.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}
