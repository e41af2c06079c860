//! Isolines of a regular grid of values (marching squares), joined into polylines, and the
//! isolux / false-colour plan pictures of a calculation grid.

pub use crate::atlas::{surfaces_svg, SurfaceScale};
use crate::colormap::{encode_rgb_png, viridis, viridis_hex};
use crate::labels::{Placer, Rect};
use crate::rooms::LIGHT_COLOUR;
pub use crate::rooms::{PlanRoom, PlanTask};
use crate::smooth::{lattice, lattice_to, march, Border, Lattice};
pub use crate::smooth::{levels_for, rotate_quarter, Axis, DF_LEVELS_PERCENT};
use crate::svg::{Anchor, Svg};
use crate::ticks::{label, nice_ticks};
use crate::PlotError;
use std::collections::HashMap;

/// Values on a grid of cell centres: `values[j * n1 + i]` at (u, v) = ((i + ½)/n1 · len1,
/// (j + ½)/n2 · len2), with how to label the picture's axes and which isolines to draw.
#[derive(Clone, Debug)]
pub struct Field<'a> {
    /// Points along u.
    pub n1: usize,
    /// Points along v.
    pub n2: usize,
    /// Length along u, m.
    pub len1: f64,
    /// Length along v, m.
    pub len2: f64,
    /// Values, u index fastest.
    pub values: &'a [f64],
    /// The scene coordinates along u and v (from [`Field::new`]: edge 1 and edge 2).
    pub axes: [Axis; 2],
    /// The isoline levels; `None`: chosen for the values' range ([`levels_for`]).
    pub levels: Option<&'a [f64]>,
    /// Per value, whether the point is left out (off the floor, inside a solid): a white
    /// cell, no isolines over it, and not in the colour scale or the levels' range. `None`:
    /// every point is kept.
    pub mask: Option<&'a [bool]>,
    /// Rooms drawn on the plan (floor outline, openings); the plot area grows to hold their
    /// floors. Empty: the plot area is the grid.
    pub rooms: &'a [PlanRoom],
    /// Task areas drawn on the plan, with their bands.
    pub tasks: &'a [PlanTask],
}

impl<'a> Field<'a> {
    /// A field whose axes are the grid's edges from its corner, with levels chosen for its
    /// range.
    pub fn new(n1: usize, n2: usize, len1: f64, len2: f64, values: &'a [f64]) -> Field<'a> {
        Field {
            n1,
            n2,
            len1,
            len2,
            values,
            axes: [Axis::edge(1), Axis::edge(2)],
            levels: None,
            mask: None,
            rooms: &[],
            tasks: &[],
        }
    }

    /// Whether value `k` is left out (see [`Field::mask`]).
    fn masked(&self, k: usize) -> bool {
        self.mask.and_then(|m| m.get(k).copied()).unwrap_or(false)
    }

    /// The values that are not masked.
    fn kept(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.values.len())
            .filter(|&k| !self.masked(k))
            .map(|k| self.values[k])
    }

    /// Whether the point (u, v), m, lies in a masked cell.
    fn masked_at(&self, (u, v): (f64, f64)) -> bool {
        let cell = |x: f64, len: f64, n: usize| {
            ((x / len.max(1e-300) * n as f64).floor().max(0.0) as usize).min(n.saturating_sub(1))
        };
        let (i, j) = (cell(u, self.len1, self.n1), cell(v, self.len2, self.n2));
        self.masked(j * self.n1 + i)
    }

    /// `line` cut into its runs outside masked cells (runs of one point dropped).
    fn unmasked_runs(&self, line: Vec<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
        if self.mask.is_none() {
            return vec![line];
        }
        let mut runs = vec![Vec::new()];
        for p in line {
            if self.masked_at(p) {
                runs.push(Vec::new());
            } else {
                runs.last_mut().expect("one run at least").push(p);
            }
        }
        runs.retain(|r| r.len() > 1);
        runs
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.n1 + i]
    }

    /// The smooth interpolant out to the border.
    fn lattice(&self) -> Lattice {
        lattice(self.n1, self.n2, self.len1, self.len2, self.values)
    }

    /// The isoline levels: given, or chosen for the range.
    fn levels(&self) -> Vec<f64> {
        let (lo, hi) = self
            .kept()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        match self.levels {
            Some(l) => l.iter().copied().filter(|&x| x > lo && x < hi).collect(),
            None => levels_for(lo, hi),
        }
    }
}

/// The isolines of `level` as polylines in (u, v) metres, on the smooth interpolant of the
/// values (Catmull–Rom within cells, out to the grid's border).
pub fn isolines(f: &Field, level: f64) -> Vec<Vec<(f64, f64)>> {
    march(&f.lattice(), level)
}

fn key(p: (f64, f64)) -> (i64, i64) {
    ((p.0 * 1e7).round() as i64, (p.1 * 1e7).round() as i64)
}

pub(crate) fn join(segs: Vec<((f64, f64), (f64, f64))>) -> Vec<Vec<(f64, f64)>> {
    let mut ends: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (k, s) in segs.iter().enumerate() {
        ends.entry(key(s.0)).or_default().push(k);
        ends.entry(key(s.1)).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut out = Vec::new();
    for start in 0..segs.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut line = vec![segs[start].0, segs[start].1];
        // Extend at the tail, then at the head.
        for forward in [true, false] {
            loop {
                let tip = if forward {
                    *line.last().unwrap_or(&(0.0, 0.0))
                } else {
                    line[0]
                };
                let next = ends
                    .get(&key(tip))
                    .and_then(|v| v.iter().copied().find(|&k| !used[k]));
                let Some(k) = next else { break };
                used[k] = true;
                let s = segs[k];
                let other = if key(s.0) == key(tip) { s.1 } else { s.0 };
                if forward {
                    line.push(other);
                } else {
                    line.insert(0, other);
                }
            }
        }
        out.push(line);
    }
    out
}

/// A marker on the plan (e.g. a luminaire), in (u, v) metres.
#[derive(Clone, Debug)]
pub struct PlanMarker {
    /// Position along u, m.
    pub u: f64,
    /// Position along v, m.
    pub v: f64,
    /// Label.
    pub label: String,
    /// For a linear light, its axis as points (u, v) in m, drawn as a line; empty for a
    /// point-like light.
    pub line: Vec<(f64, f64)>,
    /// For a light with a luminous area (a luminaire's opening, an area light), its outline
    /// as points (u, v) in m, drawn as a polygon; empty for a point-like light.
    pub outline: Vec<(f64, f64)>,
}

/// The most height of a plan's plot area, px: a long, narrow grid is drawn narrower, not
/// taller (a 0.1 × 100 m grid made a 1.6-million-pixel-high picture: 20 GB to render).
const MAX_PLOT_HEIGHT: f64 = 1600.0;

/// Font sizes of the plans, px (at the SVG's nominal 900 px width; a report prints it
/// about 190 mm wide, so 14 px reads as about 8.5 pt).
const TITLE_PX: f64 = 17.0;
const TICK_PX: f64 = 14.0;
const NAME_PX: f64 = 15.0;
const NOTE_PX: f64 = 13.0;

/// Where a plan's plot area lies: the view (u0, v0)–(u1, v1) in m drawn from (`left`,
/// `top`) px at `scale` px per m.
#[derive(Clone, Copy, Debug)]
struct Layout {
    left: f64,
    top: f64,
    scale: f64,
    view: [f64; 4],
    plot_w: f64,
    plot_h: f64,
    /// The picture's height, px.
    height: f64,
}

impl Layout {
    fn x(&self, u: f64) -> f64 {
        self.left + (u - self.view[0]) * self.scale
    }
    fn y(&self, v: f64) -> f64 {
        self.top + self.plot_h - (v - self.view[1]) * self.scale
    }
    /// The baseline of the first line below the axes.
    fn below(&self) -> f64 {
        self.top + self.plot_h + 66.0
    }
}

fn plan_layout(f: &Field, width: f64) -> Layout {
    let (left, top, right, bottom) = (84.0, 70.0, 40.0, 140.0);
    let view = crate::rooms::view(f.rooms, f.len1, f.len2);
    let (w, h) = (view[2] - view[0], view[3] - view[1]);
    let scale = ((width - left - right) / w).min(MAX_PLOT_HEIGHT / h);
    let plot_h = h * scale;
    Layout {
        left,
        top,
        scale,
        view,
        plot_w: w * scale,
        plot_h,
        height: (top + plot_h + bottom).max(300.0),
    }
}

/// Draws a scale bar (a round length about a quarter of the view's width) below the axes at
/// the left; returns the baseline below it for the notes.
fn scale_bar(svg: &mut Svg, l: &Layout) -> f64 {
    let w = l.view[2] - l.view[0];
    let bar = nice_ticks(0.0, w / 4.0, 2).get(1).copied().unwrap_or(1.0);
    let by = l.below();
    svg.rect(l.left, by - 7.0, bar * l.scale, 7.0, "#333", None, 0.0);
    svg.text(
        l.left + bar * l.scale + 8.0,
        by,
        &format!("{} m", label(bar, bar)),
        TICK_PX,
        Anchor::Start,
        "#333",
    );
    by + 24.0
}

/// The legend lines under a plan, from `y` down.
fn notes(svg: &mut Svg, l: &Layout, y: f64, lines: &[String]) {
    let lines = lines.iter().flat_map(|t| t.split('\n'));
    for (k, t) in lines.filter(|t| !t.is_empty()).enumerate() {
        svg.text(
            l.left,
            y + 19.0 * k as f64,
            t,
            NOTE_PX,
            Anchor::Start,
            "#444",
        );
    }
}

/// Ticks and names of a plan's axes in scene coordinates, below and left of the plot area.
fn plan_axes(svg: &mut Svg, f: &Field, l: &Layout) {
    let [a1, a2] = &f.axes;
    let [u0, v0, u1, v1] = l.view;
    let step = |t: &[(f64, f64)]| {
        if t.len() > 1 {
            (t[1].1 - t[0].1).abs()
        } else {
            1.0
        }
    };
    let (yb, xl) = (l.y(v0), l.x(u0));
    let t1 = a1.ticks_between(u0, u1, 8);
    let s1 = step(&t1);
    for &(u, t) in &t1 {
        svg.line(l.x(u), yb, l.x(u), yb + 5.0, "#333", 1.0);
        svg.text(
            l.x(u),
            yb + 21.0,
            &label(t, s1),
            TICK_PX,
            Anchor::Middle,
            "#333",
        );
    }
    let t2 = a2.ticks_between(v0, v1, 6);
    let s2 = step(&t2);
    for &(v, t) in &t2 {
        svg.line(xl - 5.0, l.y(v), xl, l.y(v), "#333", 1.0);
        svg.text(
            xl - 8.0,
            l.y(v) + 5.0,
            &label(t, s2),
            TICK_PX,
            Anchor::End,
            "#333",
        );
    }
    let name = |a: &Axis| format!("{} (m)", a.name);
    let mid = 0.5 * (u0 + u1);
    svg.text(
        l.x(mid),
        yb + 42.0,
        &name(a1),
        NAME_PX,
        Anchor::Middle,
        "#222",
    );
    svg.vertical_text(22.0, l.y(0.5 * (v0 + v1)), &name(a2), NAME_PX);
}

/// Opens a group clipped to the plot area (closed by `</g>`): lines, outlines and markers
/// never spill over the axes.
fn clip_to(svg: &mut Svg, id: &str, l: &Layout) {
    svg.raw(&format!(
        r#"<clipPath id="{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath><g clip-path="url(#{id})">"#,
        l.left, l.top, l.plot_w, l.plot_h
    ));
}

/// The dark edge drawn under the false-colour maps' white surface outlines, so that an
/// outline on the white margin (a wall along the grid's border) shows too.
const OUTLINE_EDGE: &str = "#333333";

/// Surface outlines in (u, v), drawn in `colour` (on an `edge` colour beneath, if any), the
/// field's rooms and tasks, the light
/// markers (in [`LIGHT_COLOUR`]) and the tasks' names where they collide with none of
/// these; returns what is drawn, for the labels drawn after (the isolines').
fn overlay(
    svg: &mut Svg,
    f: &Field,
    markers: &[PlanMarker],
    outlines: &[Vec<(f64, f64)>],
    l: &Layout,
    (id, colour, edge): (&str, &str, Option<&str>),
) -> Placer {
    let (x, y) = (|u| l.x(u), |v| l.y(v));
    let mut placer = Placer::new(Rect {
        x0: l.left,
        y0: l.top,
        x1: l.left + l.plot_w,
        y1: l.top + l.plot_h,
    });
    for o in outlines {
        let pts: Vec<(f64, f64)> = o.iter().map(|&(u, v)| (x(u), y(v))).collect();
        if edge.is_some() {
            svg.polygon(&pts, "none", edge, 3.0);
        }
        svg.polygon(&pts, "none", Some(colour), 1.2);
        placer.line(&pts, true);
    }
    let to_px = |(u, v)| (x(u), y(v));
    crate::rooms::draw(svg, id, f.rooms, f.tasks, &to_px);
    crate::rooms::obstacles(&mut placer, f.rooms, f.tasks, &to_px);
    for m in markers {
        let (px, py) = (x(m.u), y(m.v));
        if m.line.len() >= 2 {
            let pts: Vec<(f64, f64)> = m.line.iter().map(|&(u, v)| (x(u), y(v))).collect();
            svg.polyline(&pts, LIGHT_COLOUR, 4.0);
            placer.line(&pts, false);
            continue;
        }
        if m.outline.len() >= 3 {
            let pts: Vec<(f64, f64)> = m.outline.iter().map(|&(u, v)| (x(u), y(v))).collect();
            svg.polygon(&pts, "none", Some(LIGHT_COLOUR), 1.8);
            placer.line(&pts, true);
            // An opening smaller than the marker gets the marker too, to be seen.
            if !point_marked(m, l) {
                continue;
            }
        }
        svg.circle(px, py, 6.0, "none", Some(LIGHT_COLOUR), 1.8);
        svg.line(px - 6.0, py, px + 6.0, py, LIGHT_COLOUR, 1.2);
        svg.line(px, py - 6.0, px, py + 6.0, LIGHT_COLOUR, 1.2);
        placer.mark(Rect::around(px, py, 7.0));
    }
    crate::rooms::task_labels(svg, f.tasks, &to_px, &mut placer);
    placer
}

/// The least margin, px, between a plan's title and the picture's sides.
const TITLE_MARGIN: f64 = 12.0;

/// A plan's title, centred at the top of a picture `width` px wide: one line in
/// [`title_px`], or two ([`title_lines`]) where one would be smaller than [`TITLE_MIN_PX`].
fn plan_title(svg: &mut Svg, title: &str, width: f64) {
    for (k, (line, px)) in title_lines(title, width).iter().enumerate() {
        let y = 30.0 + k as f64 * (px + 4.0);
        svg.bold_text(width / 2.0, y, line, *px, Anchor::Middle);
    }
}

/// The height a title takes below its first line, px: 0 for one line, the second line's
/// ([`plan_title`]'s step) for two.
fn title_extra_px(title: &str, width: f64) -> f64 {
    let lines = title_lines(title, width);
    lines.iter().skip(1).map(|(_, px)| px + 4.0).sum()
}

/// The smallest size of a title's line, px: below it a long title goes on two lines (it was
/// set down to 6 px, unreadable).
const TITLE_MIN_PX: f64 = 11.0;

/// The lines of a title and their sizes, px: the title in [`title_px`] when that is at
/// least [`TITLE_MIN_PX`]; else two lines, split at the " — " or ", " or space nearest its
/// middle, each at the size that fits (at least [`TITLE_MIN_PX`], a line still too wide cut
/// with "…").
fn title_lines(title: &str, width: f64) -> Vec<(String, f64)> {
    let px = title_px(title, width);
    if px >= TITLE_MIN_PX {
        return vec![(title.to_string(), px)];
    }
    let Some((end, start)) = title_break(title) else {
        return vec![(fitted(title, width), TITLE_MIN_PX)];
    };
    let (a, b) = (&title[..end], &title[start..]);
    let px = title_px(a, width).min(title_px(b, width)).max(TITLE_MIN_PX);
    vec![(fitted(a, width), px), (fitted(b, width), px)]
}

/// Where to break a title, (end of the first line, start of the second): at the " — "
/// (dropped), else the ", " (its comma kept) or else the space nearest its middle.
fn title_break(title: &str) -> Option<(usize, usize)> {
    let middle = title.len() / 2;
    let nearest = |sep: &str, kept: usize| {
        title
            .match_indices(sep)
            .map(|(i, _)| (i + kept, i + sep.len()))
            .min_by_key(|&(i, _)| i.abs_diff(middle))
    };
    nearest(" — ", 0)
        .or_else(|| nearest(", ", 1))
        .or_else(|| nearest(" ", 0))
}

/// `line`, cut in the middle with "…" to fit `width` px at [`TITLE_MIN_PX`] (whole when it
/// fits): its start and its end kept, so that two long grid names that differ at the end
/// (`…_near`, `…_far`) keep their difference in the title.
fn fitted(line: &str, width: f64) -> String {
    let room = width - 2.0 * TITLE_MARGIN;
    let fits = |s: &str| crate::bold_text_width(s, TITLE_MIN_PX).is_none_or(|w| w <= room);
    if fits(line) {
        return line.to_string();
    }
    let chars: Vec<char> = line.chars().collect();
    // `kept` characters: the first half of them, "…", the rest from the end.
    let cut = |kept: usize| -> String {
        let head = kept.div_ceil(2);
        let tail = &chars[chars.len() - (kept - head)..];
        chars[..head]
            .iter()
            .chain(['…'].iter())
            .chain(tail)
            .collect()
    };
    let (mut lo, mut hi) = (0, chars.len());
    while lo + 1 < hi {
        let mid = (lo + hi) / 2;
        if fits(&cut(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    cut(lo)
}

/// The title's font size, px: [`TITLE_PX`], or smaller for a title that would not fit in
/// `width` px with [`TITLE_MARGIN`] each side (a long grid name: the title was clipped at
/// both ends), measured as the renderer lays it out.
fn title_px(title: &str, width: f64) -> f64 {
    let room = width - 2.0 * TITLE_MARGIN;
    match crate::bold_text_width(title, TITLE_PX) {
        Some(w) if w > room => TITLE_PX * room / w,
        _ => TITLE_PX,
    }
}

/// Whether [`overlay`] draws the marker `m` as ⊕ on the layout `l`: a point-like light, or
/// a luminous area under 12 px across (its outline too small to be seen alone).
fn point_marked(m: &PlanMarker, l: &Layout) -> bool {
    if m.line.len() >= 2 {
        return false;
    }
    m.outline.len() < 3 || {
        let pts: Vec<(f64, f64)> = m.outline.iter().map(|&(u, v)| (l.x(u), l.y(v))).collect();
        extent(&pts) < 12.0
    }
}

/// The legend's words for the lights drawn on a plan of layout `l`, only the kinds it has
/// (as [`overlay`] draws them): "lights: outlines of luminous areas, thick lines: linear
/// lights, ⊕ point-like"; empty without markers.
fn lights_legend(markers: &[PlanMarker], l: &Layout) -> String {
    let linear = markers.iter().any(|m| m.line.len() >= 2);
    let area = markers
        .iter()
        .any(|m| m.line.len() < 2 && m.outline.len() >= 3);
    let point = markers.iter().any(|m| point_marked(m, l));
    let parts: Vec<&str> = [
        (area, "outlines of luminous areas"),
        (linear, "thick lines: linear lights"),
        (point, "⊕ point-like"),
    ]
    .into_iter()
    .filter_map(|(drawn, words)| drawn.then_some(words))
    .collect();
    match parts.is_empty() {
        true => String::new(),
        false => format!("lights: {}", parts.join(", ")),
    }
}

/// The plot area's ground: white, the grid's rectangle framed when the view is larger.
fn plot_ground(svg: &mut Svg, f: &Field, l: &Layout, fill: &str) {
    svg.rect(l.left, l.top, l.plot_w, l.plot_h, "#ffffff", None, 0.0);
    let (gx, gy) = (l.x(0.0), l.y(f.len2));
    let larger = l.view != [0.0, 0.0, f.len1, f.len2];
    let frame = larger.then_some("#aaaaaa");
    svg.rect(gx, gy, f.len1 * l.scale, f.len2 * l.scale, fill, frame, 0.8);
}

/// The larger side of the box around `pts`.
pub(crate) fn extent(pts: &[(f64, f64)]) -> f64 {
    let span = |f: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = pts
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        hi - lo
    };
    span(|p| p.0).max(span(|p| p.1))
}

/// The isolux plan of a grid: labelled contours (smooth, out to the border) at levels chosen
/// for the range, markers, outlines, the field's rooms and tasks, axes in scene
/// coordinates, scale bar, title.
pub fn isolux_svg(
    f: &Field,
    title: &str,
    unit: &str,
    markers: &[PlanMarker],
    outlines: &[Vec<(f64, f64)>],
) -> Result<String, PlotError> {
    if f.values.is_empty() {
        return Err(PlotError::Empty("no values".into()));
    }
    let width = 900.0;
    let l = plan_layout(f, width);
    let mut svg = Svg::new(width, l.height);
    plan_title(&mut svg, title, width);
    plot_ground(&mut svg, f, &l, "#fafafa");
    plan_axes(&mut svg, f, &l);
    let levels = f.levels();
    let step = levels
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let step = if step.is_finite() { step } else { 1.0 };
    clip_to(&mut svg, "plan", &l);
    let lattice = f.lattice();
    let mut labels = Vec::new();
    for (k, &lv) in levels.iter().enumerate() {
        let t = if levels.len() > 1 {
            k as f64 / (levels.len() - 1) as f64
        } else {
            0.5
        };
        let colour = viridis_hex(t);
        for line in march(&lattice, lv)
            .into_iter()
            .flat_map(|l| f.unmasked_runs(l))
        {
            let pts: Vec<(f64, f64)> = line.iter().map(|&(u, v)| (l.x(u), l.y(v))).collect();
            svg.polyline(&pts, &colour, 1.8);
            if line.len() >= 6 {
                let mid = line[line.len() / 2];
                labels.push((l.x(mid.0), l.y(mid.1), label(lv, step).to_string()));
            }
        }
    }
    let placer = overlay(&mut svg, f, markers, outlines, &l, ("plan", "#555", None));
    isoline_labels(&mut svg, f, &l, labels, &placer);
    svg.raw("</g>");
    svg.rect(l.left, l.top, l.plot_w, l.plot_h, "none", Some("#333"), 1.2);
    let by = scale_bar(&mut svg, &l);
    let surfaces = if outlines.is_empty() {
        ""
    } else {
        "; grey outlines: surfaces"
    };
    let lights = match lights_legend(markers, &l) {
        l if l.is_empty() => l,
        l => format!("; {l}"),
    };
    let lines = [
        format!("isolines in {unit}{lights}{surfaces}"),
        crate::rooms::legend(f.rooms, f.tasks),
    ];
    notes(&mut svg, &l, by, &lines);
    Ok(svg.finish())
}

/// The isolines' labels on a white halo, one per polyline, skipping overlaps, those too
/// near the grid's border and those on what `drawn` holds (lights, outlines, task names).
fn isoline_labels(
    svg: &mut Svg,
    f: &Field,
    l: &Layout,
    labels: Vec<(f64, f64, String)>,
    drawn: &Placer,
) {
    let mut placed: Vec<(f64, f64)> = Vec::new();
    let inside = |lx: f64, ly: f64| {
        lx > l.x(0.0) + 22.0
            && lx < l.x(f.len1) - 22.0
            && ly > l.y(f.len2) + 14.0
            && ly < l.y(0.0) - 6.0
    };
    for (lx, ly, t) in labels {
        let crowded = placed
            .iter()
            .any(|&(a, b)| (a - lx).abs() < 48.0 && (b - ly).abs() < 17.0);
        let w = 8.5 * t.chars().count() as f64 + 6.0;
        let halo = Rect {
            x0: lx - w / 2.0,
            y0: ly - 12.0,
            x1: lx + w / 2.0,
            y1: ly + 5.0,
        };
        if crowded || !inside(lx, ly) || !drawn.is_free(&halo) {
            continue;
        }
        placed.push((lx, ly));
        svg.rect(lx - w / 2.0, ly - 12.0, w, 17.0, "#ffffff", None, 0.0);
        svg.text(lx, ly + 1.0, &t, 13.0, Anchor::Middle, "#111");
    }
}

/// The colour scale (viridis, 0 to `top_value`) as a vertical bar at (lx, top) of height
/// `h`, labelled at `ticks`, with `unit` above it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn colour_legend(
    svg: &mut Svg,
    lx: f64,
    top: f64,
    h: f64,
    ticks: &[f64],
    top_value: f64,
    unit: &str,
) {
    let st = if ticks.len() > 1 {
        ticks[1] - ticks[0]
    } else {
        top_value
    };
    let labelled: Vec<(f64, String)> = ticks.iter().map(|&t| (t, label(t, st))).collect();
    colour_legend_labelled(svg, lx, top, h, &labelled, top_value, unit);
}

/// A vertical colour bar from 0 to `top_value` with ticks at the given values and labels.
pub(crate) fn colour_legend_labelled(
    svg: &mut Svg,
    lx: f64,
    top: f64,
    h: f64,
    ticks: &[(f64, String)],
    top_value: f64,
    unit: &str,
) {
    let lw = 18.0;
    let steps = 64;
    for k in 0..steps {
        let t = k as f64 / steps as f64;
        let yy = top + h * (1.0 - (k + 1) as f64 / steps as f64);
        svg.rect(
            lx,
            yy,
            lw,
            h / steps as f64 + 0.5,
            &viridis_hex(t + 0.5 / steps as f64),
            None,
            0.0,
        );
    }
    svg.rect(lx, top, lw, h, "none", Some("#333"), 1.0);
    for (t, text) in ticks {
        let yy = top + h * (1.0 - t / top_value);
        svg.line(lx + lw, yy, lx + lw + 4.0, yy, "#333", 1.0);
        svg.text(
            lx + lw + 7.0,
            yy + 5.0,
            text,
            TICK_PX,
            Anchor::Start,
            "#333",
        );
    }
    svg.text(lx, top - 12.0, unit, NAME_PX, Anchor::Start, "#222");
}

/// The colour scale's ticks and top for values up to `hi`.
pub(crate) fn legend_scale(hi: f64) -> (Vec<f64>, f64) {
    let ticks = nice_ticks(0.0, hi.max(1e-300), 6);
    let top_value = ticks
        .last()
        .copied()
        .filter(|&t| t >= hi)
        .unwrap_or(hi)
        .max(1e-300);
    (ticks, top_value)
}

/// The false-colour plan of a grid with a colour legend, axes in scene coordinates, and the
/// outlines and markers clipped to the picture, as SVG with an embedded image.
pub fn false_colour_svg(
    f: &Field,
    title: &str,
    unit: &str,
    markers: &[PlanMarker],
    outlines: &[Vec<(f64, f64)>],
) -> Result<String, PlotError> {
    false_colour_with(f, (title, unit), markers, outlines, None)
}

/// A false-colour map's colour scale fixed from 0 to `top` instead of chosen for the values
/// (the annual DA/UDI/ASE maps: comparable from room to room), a note saying so, and a
/// legend entry for the masked (excluded) cells.
#[derive(Clone, Copy, Debug)]
pub struct FixedScale<'a> {
    /// The top of the scale, in the values' unit (a value above it takes the top colour).
    pub top: f64,
    /// The note stating the scale ("colour scale fixed at 0–100 %"); lines after a `\n`
    /// are drawn below it, each on its own row.
    pub note: &'a str,
    /// What the masked cells are, for the note line under the plan; when some cell is
    /// masked, they are drawn grey and hatched ([`EXCLUDED_PATTERN`]), unlike the white
    /// outside the grid, and a swatch of that hatch labelled "excluded" is drawn under the
    /// colour bar.
    pub excluded: &'a str,
    /// A threshold marked on the map (the ASE map's 250 h), or none.
    pub mark: Option<Mark<'a>>,
}

/// A threshold marked on a fixed-scale map: its isoline (black, dashed, on a white halo,
/// on the smooth interpolant as the isolux plans' lines), a black dot on every kept cell
/// whose value is above it, and a dashed tick across the colour bar labelled `label`.
#[derive(Clone, Copy, Debug)]
pub struct Mark<'a> {
    /// The threshold, in the values' unit.
    pub level: f64,
    /// The colour bar's label of the threshold ("250 h").
    pub label: &'a str,
    /// The note line under the plan saying what the line and the dots mean.
    pub note: &'a str,
}

/// The id of the hatch pattern of excluded cells on the fixed-scale maps (and of their
/// legend swatch).
pub const EXCLUDED_PATTERN: &str = "excluded-hatch";

/// The grey under the hatch of excluded cells (the raster's colour for them).
const EXCLUDED_GREY: [u8; 3] = [214, 214, 214];

/// [`false_colour_svg`] with the colour scale fixed ([`FixedScale`]) and no light markers.
pub fn false_colour_fixed_svg(
    f: &Field,
    title: &str,
    unit: &str,
    outlines: &[Vec<(f64, f64)>],
    scale: &FixedScale,
) -> Result<String, PlotError> {
    false_colour_with(f, (title, unit), &[], outlines, Some(scale))
}

/// The ticks of a scale fixed from 0 to `top` (none above it) and its top.
fn fixed_ticks(top: f64) -> (Vec<f64>, f64) {
    let top = top.max(1e-300);
    let ticks = nice_ticks(0.0, top, 6)
        .into_iter()
        .filter(|&t| t <= top * (1.0 + 1e-12))
        .collect();
    (ticks, top)
}

fn false_colour_with(
    f: &Field,
    (title, unit): (&str, &str),
    markers: &[PlanMarker],
    outlines: &[Vec<(f64, f64)>],
    fixed: Option<&FixedScale>,
) -> Result<String, PlotError> {
    if f.values.is_empty() {
        return Err(PlotError::Empty("no values".into()));
    }
    let width = 900.0;
    let mut l = plan_layout(f, width - 90.0);
    // A title on two lines: the plot and the colour bar (its unit above it) lower by the
    // second line, which ran into the unit.
    let extra = title_extra_px(title, width);
    l.top += extra;
    l.height += extra;
    let any_masked = (0..f.values.len()).any(|k| f.masked(k));
    if let Some(s) = fixed {
        // Room for the scale's note, the excluded cells' line, the mark's and the glazing's.
        let glazing = crate::rooms::legend(f.rooms, f.tasks).matches('\n').count();
        // A note of several lines (the annual maps' partial year) takes one row each.
        let more = s.note.matches('\n').count();
        l.height += 38.0 + 19.0 * (glazing + more + usize::from(s.mark.is_some())) as f64;
    }
    let mut svg = Svg::new(width, l.height);
    let hi = f.kept().fold(0.0, f64::max);
    let (ticks, top_value) = match fixed {
        Some(s) => fixed_ticks(s.top),
        None => legend_scale(hi),
    };
    // Image: row 0 at the top = highest v.
    let mut rgb = Vec::with_capacity(f.n1 * f.n2 * 3);
    for j in (0..f.n2).rev() {
        for i in 0..f.n1 {
            if f.masked(j * f.n1 + i) {
                let hatched = fixed.is_some();
                rgb.extend_from_slice(if hatched { &EXCLUDED_GREY } else { &[255; 3] });
            } else {
                rgb.extend_from_slice(&viridis(f.at(i, j) / top_value));
            }
        }
    }
    let png = encode_rgb_png(f.n1 as u32, f.n2 as u32, &rgb)?;
    plan_title(&mut svg, title, width);
    plot_ground(&mut svg, f, &l, "#ffffff");
    let (gw, gh) = (f.len1 * l.scale, f.len2 * l.scale);
    svg.png_image(l.x(0.0), l.y(f.len2), gw, gh, &png);
    plan_axes(&mut svg, f, &l);
    clip_to(&mut svg, "false-colour", &l);
    if fixed.is_some() && any_masked {
        hatch_masked(&mut svg, f, &l);
    }
    if let Some(m) = fixed.and_then(|s| s.mark.as_ref()) {
        draw_mark(&mut svg, f, &l, m);
    }
    overlay(
        &mut svg,
        f,
        markers,
        outlines,
        &l,
        ("false-colour", "#ffffff", Some(OUTLINE_EDGE)),
    );
    svg.raw("</g>");
    svg.rect(l.left, l.top, l.plot_w, l.plot_h, "none", Some("#333"), 1.0);
    let lx = l.left + l.plot_w + 30.0;
    colour_legend(&mut svg, lx, l.top, l.plot_h, &ticks, top_value, unit);
    if let Some(m) = fixed.and_then(|s| s.mark.as_ref()) {
        mark_on_legend(&mut svg, (lx, l.top, l.plot_h), &ticks, top_value, m);
    }
    let by = scale_bar(&mut svg, &l);
    let surfaces = if outlines.is_empty() {
        ""
    } else {
        "white outlines edged black: surfaces; "
    };
    let lights = lights_legend(markers, &l);
    let mut lines = vec![
        format!("{surfaces}{lights}")
            .trim_end_matches("; ")
            .to_string(),
        crate::rooms::legend(f.rooms, f.tasks),
    ];
    if let Some(s) = fixed {
        if let Some(m) = &s.mark {
            lines.push(m.note.to_string());
        }
        lines.push(s.note.to_string());
        if any_masked {
            excluded_swatch(&mut svg, lx, l.top + l.plot_h + 14.0);
            lines.push(format!("hatched grey cells: {}", s.excluded));
        }
    }
    notes(&mut svg, &l, by, &lines);
    Ok(svg.finish())
}

/// The hatch of excluded cells: grey with darker diagonal lines, `id` [`EXCLUDED_PATTERN`].
fn hatch_pattern() -> String {
    let [r, g, b] = EXCLUDED_GREY;
    format!(
        r##"<defs><pattern id="{EXCLUDED_PATTERN}" width="7" height="7" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><rect width="7" height="7" fill="rgb({r},{g},{b})"/><line x1="0" y1="0" x2="0" y2="7" stroke="#8a8a8a" stroke-width="2.4"/></pattern></defs>"##
    )
}

/// The masked cells of `f` hatched (one rectangle per run of them along a row; drawn over
/// the raster, whose masked cells are the pattern's grey).
fn hatch_masked(svg: &mut Svg, f: &Field, l: &Layout) {
    svg.raw(&hatch_pattern());
    let (du, dv) = (f.len1 / f.n1 as f64, f.len2 / f.n2 as f64);
    for j in 0..f.n2 {
        let mut i = 0;
        while i < f.n1 {
            let start = i;
            while i < f.n1 && f.masked(j * f.n1 + i) {
                i += 1;
            }
            if i == start {
                i += 1;
                continue;
            }
            let (x0, x1) = (l.x(start as f64 * du), l.x(i as f64 * du));
            let (y0, y1) = (l.y((j + 1) as f64 * dv), l.y(j as f64 * dv));
            svg.raw(&format!(
                r#"<rect x="{x0:.2}" y="{y0:.2}" width="{:.2}" height="{:.2}" fill="url(#{EXCLUDED_PATTERN})"/>"#,
                x1 - x0,
                y1 - y0
            ));
        }
    }
}

/// A [`Mark`] on the plan: its isoline over the kept cells, and a dot on each kept cell
/// above it.
fn draw_mark(svg: &mut Svg, f: &Field, l: &Layout, m: &Mark) {
    // Held past the outermost sensors: a linear trend there would bend the line into the
    // border's half cells (a corner beside the window's sun patch), past sensors over it.
    let held = lattice_to(f.n1, f.n2, f.len1, f.len2, f.values, Border::Held);
    for line in march(&held, m.level)
        .into_iter()
        .flat_map(|x| f.unmasked_runs(x))
    {
        let pts: Vec<(f64, f64)> = line.iter().map(|&(u, v)| (l.x(u), l.y(v))).collect();
        crate::rooms::haloed(svg, &pts, false, "#000000", 2.2, "9 5");
    }
    let (du, dv) = (f.len1 / f.n1 as f64, f.len2 / f.n2 as f64);
    let r = (0.14 * du.min(dv) * l.scale).clamp(1.5, 4.5);
    for j in 0..f.n2 {
        for i in 0..f.n1 {
            if !f.masked(j * f.n1 + i) && f.at(i, j) > m.level {
                let (x, y) = (l.x((i as f64 + 0.5) * du), l.y((j as f64 + 0.5) * dv));
                svg.circle(x, y, r, "#000000", Some("#ffffff"), 1.2);
            }
        }
    }
}

/// A [`Mark`] on the colour bar at (`lx`, `top`) of height `h`: a dashed tick across it and
/// its label at the right, moved off the nearest tick label when they would overlap.
fn mark_on_legend(
    svg: &mut Svg,
    (lx, top, h): (f64, f64, f64),
    ticks: &[f64],
    top_value: f64,
    m: &Mark,
) {
    let y_of = |t: f64| top + h * (1.0 - t / top_value);
    let yy = y_of(m.level);
    crate::rooms::haloed(
        svg,
        &[(lx - 5.0, yy), (lx + 23.0, yy)],
        false,
        "#000000",
        2.2,
        "4 2",
    );
    let mut ly = yy + 5.0;
    if let Some(near) = ticks
        .iter()
        .map(|&t| y_of(t) + 5.0)
        .min_by(|a, b| (a - ly).abs().total_cmp(&(b - ly).abs()))
    {
        if (near - ly).abs() < 0.5 {
            // On a tick: its label names the level already (a second one moved off it would
            // seem to point elsewhere); the note says what the dashes mean.
            return;
        }
        if (near - ly).abs() < 16.0 {
            ly = if ly < near { near - 16.0 } else { near + 16.0 };
        }
    }
    svg.text(lx + 25.0, ly, m.label, TICK_PX, Anchor::Start, "#000");
}

/// The legend entry of masked cells: a swatch of their hatch with a border at (`x`, `y`),
/// px, and "excluded" beside it (the note line below the plan says what they are).
fn excluded_swatch(svg: &mut Svg, x: f64, y: f64) {
    svg.raw(&format!(
        r##"<rect x="{x:.2}" y="{y:.2}" width="18" height="14" fill="url(#{EXCLUDED_PATTERN})" stroke="#333" stroke-width="1"/>"##
    ));
    svg.text(
        x + 25.0,
        y + 12.0,
        "excluded",
        TICK_PX,
        Anchor::Start,
        "#333",
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_isoline_has_the_right_radius() {
        // f = distance from the centre of a 100 × 100 grid over 10 × 10 m: the level-3
        // isoline is a closed circle of radius 3 around (5, 5).
        let n = 100;
        let v: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                let (u, w) = ((i as f64 + 0.5) / 10.0, (j as f64 + 0.5) / 10.0);
                ((u - 5.0).powi(2) + (w - 5.0).powi(2)).sqrt()
            })
            .collect();
        let f = Field::new(n, n, 10.0, 10.0, &v);
        let lines = isolines(&f, 3.0);
        assert_eq!(lines.len(), 1);
        let l = &lines[0];
        assert!(l.len() > 50);
        for &(u, w) in l {
            let r = ((u - 5.0).powi(2) + (w - 5.0).powi(2)).sqrt();
            assert!((r - 3.0).abs() < 0.01, "{r}");
        }
        // Closed: the ends meet.
        let (a, b) = (l[0], l[l.len() - 1]);
        assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
    }

    /// Outlines and markers outside the grid are drawn inside the clipped group only, and
    /// the axes name the scene coordinates.
    #[test]
    fn overlays_are_clipped_and_axes_are_scene_coordinates() {
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let mut f = Field::new(4, 4, 2.0, 2.0, &v);
        f.axes = [Axis::scene("x", 0.5, 1.0), Axis::scene("y", 0.5, 1.0)];
        let far = vec![vec![(-5.0, -5.0), (10.0, -5.0), (10.0, 10.0)]];
        let m = [PlanMarker {
            u: 9.0,
            v: 9.0,
            label: "L".into(),
            line: vec![],
            outline: vec![],
        }];
        for svg in [
            isolux_svg(&f, "t", "lx", &m, &far).unwrap(),
            false_colour_svg(&f, "t", "lx", &m, &far).unwrap(),
        ] {
            let open = svg.find("clip-path=\"url(#").unwrap();
            let close = open + svg[open..].find("</g>").unwrap();
            let poly = svg.find("<polygon").unwrap();
            let circle = svg.find("<circle").unwrap();
            assert!(open < poly && poly < close && open < circle && circle < close);
            assert!(svg.contains(">x (m)<") && svg.contains(">y (m)<"));
            // The first tick is the corner's scene coordinate.
            assert!(svg.contains(">0.5</text>"));
        }
    }

    /// A false-colour title on two lines keeps clear of the colour bar's unit above the bar
    /// (the second line ran into it); a one-line title leaves the layout as it was.
    #[test]
    fn a_two_line_false_colour_title_clears_the_units_line() {
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let f = Field::new(4, 4, 2.0, 2.0, &v);
        let y_of = |svg: &str, text: &str| -> Vec<f64> {
            svg.match_indices(&format!(">{text}</text>"))
                .map(|(i, _)| {
                    let tag = &svg[svg[..i].rfind("<text").unwrap()..i];
                    let y = tag.split("y=\"").nth(1).unwrap();
                    y[..y.find('"').unwrap()].parse().unwrap()
                })
                .collect()
        };
        let long = "ground floor open plan workplane of the east wing, by the windows — hours of direct sun above 1000 lx in the year (ASE: 250 h), mean 123.4 h";
        let lines = title_lines(long, 900.0);
        assert_eq!(lines.len(), 2, "{lines:?}");
        let svg = false_colour_svg(&f, long, "UNIT", &[], &[]).unwrap();
        let second = y_of(&svg, &lines[1].0)[0];
        let unit = y_of(&svg, "UNIT")[0];
        // The unit's capitals rise about 0.73 of its size; the title descends about 0.24.
        assert!(
            unit - 0.73 * NAME_PX > second + 0.24 * lines[1].1,
            "unit at {unit}, title's second line at {second}"
        );
        let one = false_colour_svg(&f, "short", "UNIT", &[], &[]).unwrap();
        assert_eq!(y_of(&one, "UNIT")[0], 58.0);
    }

    /// A title too long for the picture (a 43-character grid name before the ASE map's
    /// words) is set smaller so that it fits, measured as rendered; a short one keeps 17 px.
    #[test]
    fn a_long_title_is_set_smaller_to_fit() {
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let f = Field::new(4, 4, 2.0, 2.0, &v);
        let long = "ground floor open plan workplane, east wing — hours of direct sun above 1000 lx (ASE: > 250 h), mean 123.4 h";
        for svg in [
            isolux_svg(&f, long, "lx", &[], &[]).unwrap(),
            false_colour_svg(&f, long, "h", &[], &[]).unwrap(),
        ] {
            let px = title_px(long, 900.0);
            assert!(px < TITLE_PX, "{px}");
            let bold = svg.find("\" font-weight=\"bold\"").expect("the title");
            let size: f64 = svg[..bold].rsplit('"').next().unwrap().parse().unwrap();
            assert!((size - px).abs() < 0.01, "{size} vs {px}");
            let w = crate::bold_text_width(long, px).unwrap();
            assert!(
                w <= 900.0 - 2.0 * TITLE_MARGIN + 1.0,
                "{w} px wide at {px} px"
            );
        }
        assert_eq!(
            title_px("workplane — daylight autonomy DA300, mean 49.9 %", 900.0),
            TITLE_PX
        );
    }

    /// A title that one line would set under 11 px goes on two lines of at least 11 px
    /// that fit, every word kept (it was set down to 6 px); one unbreakable name is cut.
    #[test]
    fn a_very_long_title_goes_on_two_readable_lines() {
        let name = "ground floor open plan workplane of the east wing beside the atrium, level 2";
        let title = format!(
            "{name} — Eavg 3.69409692e8 lx, Emin 2.33214794e8, Emax 4.27731958e8, U0 0.63, Ud 0.55"
        );
        assert!(title_px(&title, 900.0) < TITLE_MIN_PX);
        let lines = title_lines(&title, 900.0);
        assert_eq!(lines.len(), 2, "{lines:?}");
        for (line, px) in &lines {
            assert!(*px >= TITLE_MIN_PX, "{px}");
            let w = crate::bold_text_width(line, *px).unwrap();
            assert!(w <= 900.0 - 2.0 * TITLE_MARGIN + 1.0, "{line}: {w} px");
        }
        assert_eq!(lines[0].0, name);
        assert!(lines[1].0.starts_with("Eavg") && lines[1].0.ends_with("Ud 0.55"));
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let svg = isolux_svg(&Field::new(4, 4, 2.0, 2.0, &v), &title, "lx", &[], &[]).unwrap();
        assert_eq!(
            svg.matches("font-weight=\"bold\"").count(),
            2,
            "two title lines"
        );
        let one = format!("{}_near", "x".repeat(400));
        let lines = title_lines(&one, 900.0);
        let line = &lines[0].0;
        assert!(lines.len() == 1 && line.contains("x…x"), "{lines:?}");
        assert!(line.starts_with("xx") && line.ends_with("x_near"), "{line}");
    }

    /// The legend names only the kinds of light drawn: a map with one luminous area (a
    /// luminaire's opening) has no "⊕ point-like" (it had, on every map with a light).
    #[test]
    fn the_legend_lists_only_the_lights_drawn() {
        let v: Vec<f64> = (0..16).map(|k| k as f64).collect();
        let f = Field::new(4, 4, 2.0, 2.0, &v);
        let marker = |outline: Vec<(f64, f64)>| PlanMarker {
            u: 1.0,
            v: 1.0,
            label: "L".into(),
            line: vec![],
            outline,
        };
        let area = [marker(vec![(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (0.5, 1.5)])];
        for svg in [
            isolux_svg(&f, "t", "lx", &area, &[]).unwrap(),
            false_colour_svg(&f, "t", "lx", &area, &[]).unwrap(),
        ] {
            assert!(svg.contains("lights: outlines of luminous areas"), "area");
            assert!(!svg.contains("point-like"), "no point-like light drawn");
        }
        let point = [marker(vec![])];
        let svg = isolux_svg(&f, "t", "lx", &point, &[]).unwrap();
        assert!(svg.contains("lights: ⊕ point-like"), "point");
        assert!(!svg.contains("luminous areas"), "no area drawn");
        // A luminous area 2 cm across on a 2 m plan is drawn with ⊕ too: the legend says so.
        let tiny = [marker(vec![
            (1.0, 1.0),
            (1.02, 1.0),
            (1.02, 1.02),
            (1.0, 1.02),
        ])];
        let svg = isolux_svg(&f, "t", "lx", &tiny, &[]).unwrap();
        assert!(
            svg.contains("lights: outlines of luminous areas, ⊕ point-like"),
            "a tiny area is marked ⊕"
        );
    }

    /// A masked corner (an L-shaped room's missing part, here at 1000) sets neither the
    /// levels nor the colour scale, and no isoline runs over it.
    #[test]
    fn masked_cells_leave_the_levels_and_carry_no_isolines() {
        // 4 × 4 over 4 × 4 m: f = u + v, but 1000 in the masked quadrant u, v > 2.
        let corner = |k: usize| k % 4 >= 2 && k / 4 >= 2;
        let v: Vec<f64> = (0..16)
            .map(|k| {
                if corner(k) {
                    1000.0
                } else {
                    (k % 4) as f64 + (k / 4) as f64 + 1.0
                }
            })
            .collect();
        let mask: Vec<bool> = (0..16).map(corner).collect();
        let mut f = Field::new(4, 4, 4.0, 4.0, &v);
        assert!(f.levels().iter().any(|&l| l > 100.0));
        f.mask = Some(&mask);
        let levels = f.levels();
        assert!(
            !levels.is_empty() && levels.iter().all(|&l| l < 5.0),
            "{levels:?}"
        );
        assert_eq!(f.kept().fold(0.0, f64::max), 5.0);
        let mut points = 0;
        for lv in levels {
            for run in march(&f.lattice(), lv)
                .into_iter()
                .flat_map(|l| f.unmasked_runs(l))
            {
                for p in run {
                    assert!(!(p.0 > 2.0 && p.1 > 2.0), "{p:?} at level {lv}");
                    points += 1;
                }
            }
        }
        assert!(points > 0);
    }

    /// A coarse grid's isolines are smooth (many points per cell) and reach the border.
    #[test]
    fn coarse_grid_isolines_are_smooth_and_reach_the_border() {
        // A 4 × 3 grid of f = u² + v over 4 × 3 m.
        let v: Vec<f64> = (0..12)
            .map(|k| {
                let (u, w) = ((k % 4) as f64 + 0.5, (k / 4) as f64 + 0.5);
                u * u + w
            })
            .collect();
        let f = Field::new(4, 3, 4.0, 3.0, &v);
        let lines = isolines(&f, 5.0);
        assert_eq!(lines.len(), 1);
        let l = &lines[0];
        assert!(l.len() > 20, "{} points", l.len());
        let on_border = |p: (f64, f64)| {
            p.0.abs() < 1e-9
                || p.1.abs() < 1e-9
                || (p.0 - 4.0).abs() < 1e-9
                || (p.1 - 3.0).abs() < 1e-9
        };
        assert!(
            on_border(l[0]) && on_border(l[l.len() - 1]),
            "{:?} {:?}",
            l[0],
            l[l.len() - 1]
        );
        // On the curve u² + v = 5 within the interpolation error of a coarse grid.
        for &(u, w) in l {
            assert!((u * u + w - 5.0).abs() < 0.3, "{u} {w}");
        }
    }

    /// A fixed-scale map with a mark: a dot on each kept cell above the level (not on the
    /// masked one above it), the level's isoline dashed, its colour-bar label and note; the
    /// masked cell hatched with the pattern of the swatch. Without a mark or mask, none.
    #[test]
    fn a_mark_dots_the_cells_above_it_and_masked_cells_are_hatched() {
        // 4 × 1 cells: 100, 300, 500, 700 h; the last masked.
        let v = [100.0, 300.0, 500.0, 700.0];
        let mask = [false, false, false, true];
        let mut f = Field::new(4, 1, 4.0, 1.0, &v);
        f.mask = Some(&mask);
        let mark = Mark {
            level: 250.0,
            label: "250 h",
            note: "what the mark means",
        };
        let scale = FixedScale {
            top: 1000.0,
            note: "fixed",
            excluded: "excluded ones",
            mark: Some(mark),
        };
        let svg = false_colour_fixed_svg(&f, "t", "h", &[], &scale).unwrap();
        assert_eq!(
            svg.matches("fill=\"#000000\" stroke=\"#ffffff\"").count(),
            2
        );
        assert!(svg.contains("stroke-dasharray=\"9 5\""));
        assert!(svg.contains(">250 h</text>") && svg.contains(">what the mark means</text>"));
        assert!(svg.contains(&format!("<pattern id=\"{EXCLUDED_PATTERN}\"")));
        let hatch = format!("fill=\"url(#{EXCLUDED_PATTERN})\"");
        assert_eq!(svg.matches(&hatch).count(), 2, "the cell and the swatch");
        assert!(svg.contains("hatched grey cells: excluded ones"));
        f.mask = None;
        let plain = FixedScale {
            mark: None,
            ..scale
        };
        let svg = false_colour_fixed_svg(&f, "t", "h", &[], &plain).unwrap();
        assert!(!svg.contains(EXCLUDED_PATTERN) && !svg.contains("9 5") && !svg.contains("250 h"));
        // A mark on a tick of the colour bar (200 of 0, 200, … 1000): the tick's label stands
        // for it, no second label moved off it; the dashes across the bar are still drawn.
        let on_tick = FixedScale {
            mark: Some(Mark {
                level: 200.0,
                label: "200 h",
                note: "on a tick",
            }),
            ..plain
        };
        let svg = false_colour_fixed_svg(&f, "t", "h", &[], &on_tick).unwrap();
        assert!(svg.contains(">200</text>") && !svg.contains(">200 h</text>"));
        assert!(svg.contains("stroke-dasharray=\"4 2\""));
    }

    /// A long, narrow grid (0.1 × 1000 m) gets a picture of bounded height: its PNG
    /// rendering allocated 100 GB and aborted `calc --out` after results.json was written.
    #[test]
    fn a_long_narrow_grid_gives_a_picture_of_bounded_size() {
        let v = [1.0, 2.0, 3.0, 4.0];
        let f = Field::new(2, 2, 0.1, 1000.0, &v);
        let l = plan_layout(&f, 900.0);
        assert!(
            l.plot_h <= MAX_PLOT_HEIGHT && l.height < 2000.0,
            "{} {}",
            l.plot_h,
            l.height
        );
        for svg in [
            isolux_svg(&f, "t", "lx", &[], &[]).unwrap(),
            false_colour_svg(&f, "t", "lx", &[], &[]).unwrap(),
        ] {
            let png = crate::encode(&svg, crate::ImageFormat::Png).unwrap();
            assert!(png.len() < 5_000_000, "{}", png.len());
        }
    }
}
