//! Plain SVG figures, written by hand so that the same data give the same bytes: the trace of a
//! run (thesis figures 5.1–5.2: robot path, source, s-elements, s-clique origins with their
//! ranges) and a bar chart of means with 90 % intervals.

use std::fmt::Write;

/// What a trace figure shows, in world coordinates (m).
pub struct Trace<'a> {
    /// Title line.
    pub title: &'a str,
    /// World rectangle `[min, max]`.
    pub world: ([f64; 2], [f64; 2]),
    /// Each robot's path.
    pub paths: &'a [Vec<[f64; 2]>],
    /// Sources.
    pub sources: &'a [[f64; 2]],
    /// S-elements.
    pub selements: &'a [[f64; 2]],
    /// S-clique origins.
    pub origins: &'a [[f64; 2]],
    /// Broadcast range drawn around each origin, m.
    pub range: f64,
}

const W: f64 = 640.0;
const MARGIN: f64 = 40.0;

/// The trace figure.
pub fn trace(t: &Trace) -> String {
    let ([x0, y0], [x1, y1]) = t.world;
    let scale = (W - 2.0 * MARGIN) / (x1 - x0).max(y1 - y0).max(1e-9);
    let h = 2.0 * MARGIN + (y1 - y0) * scale;
    let px = |p: [f64; 2]| {
        (
            MARGIN + (p[0] - x0) * scale,
            h - MARGIN - (p[1] - y0) * scale,
        )
    };
    let mut s = open(h);
    let (a, b) = (px([x0, y1]), px([x1, y0]));
    let _ = writeln!(
        s,
        r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
        a.0,
        a.1,
        b.0 - a.0,
        b.1 - a.1
    );
    let _ = writeln!(
        s,
        r#"<text x="{MARGIN:.0}" y="20">{}</text>"#,
        escape(t.title)
    );
    // Ranges are clipped to the world.
    let _ = writeln!(
        s,
        r#"<clipPath id="world"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath>"#,
        a.0,
        a.1,
        b.0 - a.0,
        b.1 - a.1
    );
    let _ = writeln!(s, r#"<g clip-path="url(#world)">"#);
    for &o in t.origins {
        let (cx, cy) = px(o);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="none" stroke="#bbb" stroke-dasharray="4 3"/>"##,
            t.range * scale
        );
    }
    s.push_str("</g>\n");
    for &e in t.selements {
        let (cx, cy) = px(e);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="1.5" fill="#777"/>"##
        );
    }
    for &o in t.origins {
        let (cx, cy) = px(o);
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="3.5" fill="#1f77b4"/>"##
        );
    }
    for path in t.paths.iter().filter(|p| !p.is_empty()) {
        let pts: Vec<String> = path
            .iter()
            .map(|&p| {
                let (x, y) = px(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#d62728" stroke-width="2"/>"##,
            pts.join(" ")
        );
    }
    for &src in t.sources {
        let (cx, cy) = px(src);
        let _ = writeln!(
            s,
            r#"<path d="M {:.1} {:.1} l 7 7 l -7 7 l -7 -7 z" fill="orange" stroke="black"/>"#,
            cx,
            cy - 7.0
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{MARGIN:.0}" y="{:.0}">path (red), source (diamond), s-elements (grey), clique origins and ranges (blue)</text>"##,
        h - 12.0
    );
    s.push_str("</svg>\n");
    s
}

/// One bar: a label, the mean and its 90 % interval.
pub struct Bar<'a> {
    /// Label under the bar.
    pub label: &'a str,
    /// Mean.
    pub mean: f64,
    /// Interval.
    pub low: f64,
    /// Interval.
    pub high: f64,
}

/// A bar chart of means with interval whiskers, titled `title`, values in `unit`.
pub fn bars(title: &str, unit: &str, bars: &[Bar]) -> String {
    let h = 360.0;
    let top = bars
        .iter()
        .map(|b| b.high.max(b.mean))
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.1;
    let plot_h = h - 2.0 * MARGIN - 20.0;
    let y = |v: f64| h - MARGIN - 20.0 - v / top * plot_h;
    let slot = (W - 2.0 * MARGIN) / bars.len().max(1) as f64;
    let mut s = open(h);
    let _ = writeln!(
        s,
        r#"<text x="{MARGIN:.0}" y="20">{} ({})</text>"#,
        escape(title),
        escape(unit)
    );
    let base = y(0.0);
    let _ = writeln!(
        s,
        r#"<line x1="{MARGIN:.0}" y1="{base:.1}" x2="{:.0}" y2="{base:.1}" stroke="black"/>"#,
        W - MARGIN
    );
    for (k, b) in bars.iter().enumerate() {
        let x = MARGIN + slot * k as f64 + slot * 0.2;
        let w = slot * 0.6;
        let _ = writeln!(
            s,
            r##"<rect x="{x:.1}" y="{:.1}" width="{w:.1}" height="{:.1}" fill="#1f77b4"/>"##,
            y(b.mean),
            base - y(b.mean)
        );
        let cx = x + w / 2.0;
        let _ = writeln!(
            s,
            r#"<line x1="{cx:.1}" y1="{:.1}" x2="{cx:.1}" y2="{:.1}" stroke="black" stroke-width="2"/>"#,
            y(b.low),
            y(b.high)
        );
        let _ = writeln!(
            s,
            r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{:.2}</text>"#,
            y(b.high) - 4.0,
            b.mean
        );
        let _ = writeln!(
            s,
            r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            base + 16.0,
            escape(b.label)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// A figure `W` wide and `h` high on a white background, open for its elements.
fn open(h: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W:.0}" height="{h:.0}" viewBox="0 0 {W:.0} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
