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

/// One point of a line chart: `x`, the mean and its interval.
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Mean.
    pub mean: f64,
    /// Interval.
    pub low: f64,
    /// Interval.
    pub high: f64,
}

/// A line chart of means with interval whiskers against `x_label` (thesis figures 5.3–5.15).
pub fn line(title: &str, x_label: &str, unit: &str, points: &[Point]) -> String {
    let h = 400.0;
    let (left, bottom) = (70.0, 50.0);
    let xs = points.iter().map(|p| p.x);
    let (xmin, xmax) = (
        xs.clone().fold(f64::INFINITY, f64::min),
        xs.fold(f64::NEG_INFINITY, f64::max),
    );
    let top = points
        .iter()
        .map(|p| p.high.max(p.mean))
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.1;
    let span = (xmax - xmin).max(1e-9);
    let px = |x: f64| left + (x - xmin) / span * (W - left - MARGIN);
    let py = |v: f64| h - bottom - v / top * (h - bottom - MARGIN);
    let mut s = open(h);
    let _ = writeln!(
        s,
        r#"<text x="{MARGIN:.0}" y="20">{}</text>"#,
        escape(title)
    );
    let (x0, y0, x1, y1) = (left, py(0.0), W - MARGIN, MARGIN);
    let _ = writeln!(
        s,
        r#"<path d="M {x0:.1} {y1:.1} L {x0:.1} {y0:.1} L {x1:.1} {y0:.1}" fill="none" stroke="black"/>"#
    );
    for k in 0..=4 {
        let v = top / 1.1 * f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{v:.2}</text>"#,
            left - 6.0,
            py(v) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        (left + W - MARGIN) / 2.0,
        h - 12.0,
        escape(x_label)
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
        left - 6.0,
        MARGIN - 8.0,
        escape(unit)
    );
    let pts: Vec<String> = points
        .iter()
        .map(|p| format!("{:.1},{:.1}", px(p.x), py(p.mean)))
        .collect();
    let _ = writeln!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#1f77b4" stroke-width="2"/>"##,
        pts.join(" ")
    );
    for p in points {
        let cx = px(p.x);
        let _ = writeln!(
            s,
            r#"<line x1="{cx:.1}" y1="{:.1}" x2="{cx:.1}" y2="{:.1}" stroke="black"/>"#,
            py(p.low),
            py(p.high)
        );
        let _ = writeln!(
            s,
            r##"<circle cx="{cx:.1}" cy="{:.1}" r="3" fill="#1f77b4"/>"##,
            py(p.mean)
        );
        let _ = writeln!(
            s,
            r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            y0 + 16.0,
            p.x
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
