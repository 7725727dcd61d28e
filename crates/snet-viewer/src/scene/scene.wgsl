// The scene's two instanced primitives. World coordinates (m) in, clip space out through the
// camera's affine map; every size has a floor in pixels so that a far zoom still shows points.

struct Camera {
    // clip = (world - center) * scale
    center: vec2<f32>,
    scale: vec2<f32>,
    // Pixels per metre (the smaller axis' scale), for the pixel floors.
    px_per_m: f32,
    // 1 when the target stores sRGB (the hardware encodes, so the shader outputs linear).
    srgb_target: u32,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> camera: Camera;

// Two triangles of the unit square, corners in [-1, 1]².
fn corner(i: u32) -> vec2<f32> {
    var c = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    return c[i];
}

fn to_linear(c: vec4<f32>) -> vec4<f32> {
    if camera.srgb_target == 0u {
        return c;
    }
    let lo = c.rgb / 12.92;
    let hi = pow((c.rgb + 0.055) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
}

fn to_clip(p: vec2<f32>) -> vec4<f32> {
    return vec4<f32>((p - camera.center) * camera.scale, 0.0, 1.0);
}

struct DiscOut {
    @builtin(position) position: vec4<f32>,
    // Position within the disc's bounding square, in pixels from the centre.
    @location(0) local_px: vec2<f32>,
    // Outer radius and ring width in pixels (width 0: filled).
    @location(1) radius_px: f32,
    @location(2) ring_px: f32,
    @location(3) colour: vec4<f32>,
};

@vertex
fn disc_vs(
    @builtin(vertex_index) vi: u32,
    @location(0) center: vec2<f32>,
    @location(1) radius: f32,
    @location(2) ring: f32,
    @location(3) min_px: f32,
    @location(4) colour: vec4<f32>,
) -> DiscOut {
    let r_px = max(radius * camera.px_per_m, min_px);
    var ring_px = 0.0;
    if ring > 0.0 {
        ring_px = max(ring * camera.px_per_m, 1.0);
    }
    // One pixel of margin for the antialiased edge.
    let half_px = r_px + 1.0;
    let c = corner(vi);
    let world = center + c * (half_px / camera.px_per_m);
    var out: DiscOut;
    out.position = to_clip(world);
    out.local_px = c * half_px;
    out.radius_px = r_px;
    out.ring_px = ring_px;
    out.colour = to_linear(colour);
    return out;
}

@fragment
fn disc_fs(in: DiscOut) -> @location(0) vec4<f32> {
    let d = length(in.local_px);
    // Coverage of the outer edge, and of the inner edge for a ring.
    var a = clamp(in.radius_px + 0.5 - d, 0.0, 1.0);
    if in.ring_px > 0.0 {
        a = a * clamp(d - (in.radius_px - in.ring_px) + 0.5, 0.0, 1.0);
    }
    if a <= 0.0 {
        discard;
    }
    return vec4<f32>(in.colour.rgb, in.colour.a * a);
}

struct SegmentOut {
    @builtin(position) position: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

@vertex
fn segment_vs(
    @builtin(vertex_index) vi: u32,
    @location(0) a: vec2<f32>,
    @location(1) b: vec2<f32>,
    @location(2) width: f32,
    @location(3) colour: vec4<f32>,
) -> SegmentOut {
    let w = max(width, 1.0 / camera.px_per_m);
    var dir = b - a;
    let len = length(dir);
    if len > 0.0 {
        dir = dir / len;
    } else {
        dir = vec2<f32>(1.0, 0.0);
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let c = corner(vi);
    // Along: a at -1, b at +1; across: half the width each side.
    let along = mix(a, b, (c.x + 1.0) * 0.5);
    var out: SegmentOut;
    out.position = to_clip(along + normal * (c.y * 0.5 * w));
    out.colour = to_linear(colour);
    return out;
}

@fragment
fn segment_fs(in: SegmentOut) -> @location(0) vec4<f32> {
    return in.colour;
}
