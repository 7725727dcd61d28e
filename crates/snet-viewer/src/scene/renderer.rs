//! [`SceneRenderer`]: draws a [`Scene`] into any wgpu render pass (an offscreen texture, the
//! egui canvas of the desktop window, a browser canvas). Two pipelines, one instance buffer
//! each, and three draw calls per frame whatever the number of s-elements and robots:
//! the strokes under the discs, the discs, the strokes over them.

use super::{Disc, Scene, Segment};
use crate::camera::CameraUniform;
use wgpu::util::DeviceExt;

/// The draw calls of one frame (the `under` strokes, the discs, the `over` strokes).
pub const DRAW_CALLS: usize = 3;

/// The clear colour of a frame on `background` (sRGB-encoded): linear for an sRGB target (the
/// GPU encodes it on the way out), as given for a plain one (the shaders encode too).
#[must_use]
fn clear_colour(background: super::Rgba, srgb_target: bool) -> wgpu::Color {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if !srgb_target {
            c
        } else if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let [r, g, b, a] = background;
    wgpu::Color {
        r: lin(r),
        g: lin(g),
        b: lin(b),
        a: f64::from(a) / 255.0,
    }
}

/// GPU state for drawing scenes into targets of one format.
pub struct SceneRenderer {
    discs: wgpu::RenderPipeline,
    segments: wgpu::RenderPipeline,
    camera: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    disc_buffer: Grow,
    segment_buffer: Grow,
    /// Instances uploaded by the last [`SceneRenderer::prepare`]: under, discs, over.
    counts: [u32; 3],
    srgb: bool,
}

/// An instance buffer that grows (doubling) when a frame needs more room.
struct Grow {
    buffer: wgpu::Buffer,
    label: &'static str,
}

impl Grow {
    fn new(device: &wgpu::Device, label: &'static str) -> Self {
        Self {
            buffer: Self::make(device, label, 64 * 1024),
            label,
        }
    }

    fn make(device: &wgpu::Device, label: &'static str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let need = bytes.len() as u64;
        if need > self.buffer.size() {
            let size = need.next_power_of_two().max(64 * 1024);
            self.buffer = Self::make(device, self.label, size);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    entry: (&str, &str),
    stride: usize,
    attributes: &[wgpu::VertexAttribute],
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(entry.0),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(entry.0),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: stride as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes,
            })],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry.1),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl SceneRenderer {
    /// A renderer for targets of `format`.
    #[must_use]
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("snet scene"),
            source: wgpu::ShaderSource::Wgsl(include_str!("scene.wgsl").into()),
        });
        let camera = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("snet camera"),
            contents: bytemuck::bytes_of(&CameraUniform::default()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("snet camera"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("snet camera"),
            layout: &bind_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: camera.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("snet scene"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let discs = pipeline(
            device,
            &layout,
            &module,
            format,
            ("disc_vs", "disc_fs"),
            size_of::<Disc>(),
            &wgpu::vertex_attr_array![
                0 => Float32x2, 1 => Float32, 2 => Float32, 3 => Float32, 4 => Unorm8x4
            ],
        );
        let segments = pipeline(
            device,
            &layout,
            &module,
            format,
            ("segment_vs", "segment_fs"),
            size_of::<Segment>(),
            &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32, 3 => Unorm8x4],
        );
        Self {
            discs,
            segments,
            camera,
            bind_group,
            disc_buffer: Grow::new(device, "snet discs"),
            segment_buffer: Grow::new(device, "snet segments"),
            counts: [0; 3],
            srgb: format.is_srgb(),
        }
    }

    /// Uploads `scene` and the camera for the next [`SceneRenderer::paint`].
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &crate::camera::Camera,
        size: [u32; 2],
    ) {
        queue.write_buffer(
            &self.camera,
            0,
            bytemuck::bytes_of(&camera.uniform(size, self.srgb)),
        );
        self.disc_buffer
            .upload(device, queue, bytemuck::cast_slice(&scene.discs));
        // Both stroke lists share one buffer: under first, over after.
        let mut strokes = Vec::with_capacity(scene.under.len() + scene.over.len());
        strokes.extend_from_slice(&scene.under);
        strokes.extend_from_slice(&scene.over);
        self.segment_buffer
            .upload(device, queue, bytemuck::cast_slice(&strokes));
        let count = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        self.counts = [
            count(scene.under.len()),
            count(scene.discs.len()),
            count(scene.over.len()),
        ];
    }

    /// A frame's commands so far: `view` (of `format`) cleared to `background`, then, when
    /// `paint`, the scene of the last [`SceneRenderer::prepare`] drawn over it. The caller adds
    /// what follows (a read-back copy) and submits.
    pub fn encode_frame(
        &self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        background: super::Rgba,
        paint: bool,
    ) -> wgpu::CommandEncoder {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("snet frame"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("snet scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear_colour(background, self.srgb)),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if paint {
                self.paint(&mut pass);
            }
        }
        encoder
    }

    /// Records the frame's draw calls into `pass` (always [`DRAW_CALLS`] of them).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        let [under, discs, over] = self.counts;
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.segments);
        pass.set_vertex_buffer(0, self.segment_buffer.buffer.slice(..));
        pass.draw(0..6, 0..under);
        pass.set_pipeline(&self.discs);
        pass.set_vertex_buffer(0, self.disc_buffer.buffer.slice(..));
        pass.draw(0..6, 0..discs);
        pass.set_pipeline(&self.segments);
        pass.set_vertex_buffer(0, self.segment_buffer.buffer.slice(..));
        pass.draw(0..6, under..under + over);
    }
}
