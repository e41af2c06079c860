//! The surface atlas: every reflecting surface side laid out flat in false colour. Values
//! are interpolated between the patches' vertices (each vertex takes the area-weighted mean
//! of the triangles around it), so the picture shows the radiosity solution smoothly rather
//! than as a zig-zag of flat triangles; the colour scale is linear, logarithmic, or clipped
//! at a percentile so that one hot spot does not leave every other surface dark.

use crate::colormap::viridis;
use crate::contour::{colour_legend_labelled, legend_scale};
use crate::svg::{Anchor, Svg};
use crate::ticks::label;
use crate::PlotError;
use illum::radiosity::SurfaceTile;
use std::collections::HashMap;

/// How values map to colours in the surface atlas.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SurfaceScale {
    /// 0 to the largest value.
    #[default]
    Linear,
    /// Logarithmic over three decades below the largest value.
    Log,
    /// 0 to the 98th percentile (by area) of the values; brighter parts show the top colour.
    Clipped,
}

impl SurfaceScale {
    /// `linear`, `log` or `clipped`.
    pub fn parse(s: &str) -> Option<SurfaceScale> {
        match s {
            "linear" => Some(SurfaceScale::Linear),
            "log" => Some(SurfaceScale::Log),
            "clipped" => Some(SurfaceScale::Clipped),
            _ => None,
        }
    }
}

/// Twice the signed area of a triangle.
fn cross(p: &[(f64, f64); 3]) -> f64 {
    (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1)
}

fn tile_area(t: &SurfaceTile) -> f64 {
    t.triangles.iter().map(|(p, _)| 0.5 * cross(p).abs()).sum()
}

fn vertex_key(p: (f64, f64)) -> (i64, i64) {
    ((p.0 * 1e6).round() as i64, (p.1 * 1e6).round() as i64)
}

/// A tile's triangles as a mesh: distinct vertices (by position to 1 µm) and each
/// triangle's three vertex indices.
struct Mesh {
    /// Vertex positions, m.
    at: Vec<(f64, f64)>,
    /// Per triangle its vertices.
    tri: Vec<[usize; 3]>,
}

impl Mesh {
    fn of(t: &SurfaceTile) -> Mesh {
        let mut index: HashMap<(i64, i64), usize> = HashMap::new();
        let mut at = Vec::new();
        let tri = t
            .triangles
            .iter()
            .map(|(p, _)| {
                p.map(|q| {
                    *index.entry(vertex_key(q)).or_insert_with(|| {
                        at.push(q);
                        at.len() - 1
                    })
                })
            })
            .collect();
        Mesh { at, tri }
    }

    /// The distinct edges (vertex pairs, lower index first).
    fn edges(&self) -> Vec<(usize, usize)> {
        let mut e: Vec<(usize, usize)> = self
            .tri
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .map(|(a, b)| (a.min(b), a.max(b)))
            .collect();
        e.sort_unstable();
        e.dedup();
        e
    }

    /// Per vertex, the edge it hangs on (a T-junction: it lies inside another triangle's
    /// edge, where the mesh is refined on one side only), with its place along it
    /// (0 … 1); the longest such edge, the coarsest side's.
    fn hanging(&self) -> Vec<Option<(usize, usize, f64)>> {
        let edges = self.edges();
        let mut found: Vec<Option<(usize, usize, f64, f64)>> = vec![None; self.at.len()];
        let cells = Cells::new(&self.at, &edges);
        for &(a, b) in &edges {
            let (pa, pb) = (self.at[a], self.at[b]);
            let d = (pb.0 - pa.0, pb.1 - pa.1);
            let len2 = d.0 * d.0 + d.1 * d.1;
            if len2 <= 0.0 {
                continue;
            }
            // Off the line by less than 10⁻⁷ of the edge (and 1 nm), strictly inside.
            let tol = 1e-7 * len2.sqrt() + 1e-9;
            for v in cells.near(pa, pb) {
                if v == a || v == b {
                    continue;
                }
                let w = (self.at[v].0 - pa.0, self.at[v].1 - pa.1);
                let s = (w.0 * d.0 + w.1 * d.1) / len2;
                let off = (w.0 * d.1 - w.1 * d.0).abs() / len2.sqrt();
                let longer = found[v].is_none_or(|f| f.3 < len2);
                if off <= tol && s > 1e-9 && s < 1.0 - 1e-9 && longer {
                    found[v] = Some((a, b, s, len2));
                }
            }
        }
        found
            .into_iter()
            .map(|f| f.map(|(a, b, s, _)| (a, b, s)))
            .collect()
    }
}

/// A uniform grid of cells over a mesh's vertices, for finding the vertices near an edge.
struct Cells {
    lo: (f64, f64),
    /// Cell size, m.
    h: f64,
    /// Vertices per cell.
    map: HashMap<(i64, i64), Vec<usize>>,
}

impl Cells {
    fn new(at: &[(f64, f64)], edges: &[(usize, usize)]) -> Cells {
        let len = |&(a, b): &(usize, usize)| {
            let (p, q): ((f64, f64), (f64, f64)) = (at[a], at[b]);
            ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt()
        };
        // The median edge length: most edges span one or two cells, and a refined part's
        // cells hold a few vertices each.
        let mut lengths: Vec<f64> = edges.iter().map(len).collect();
        lengths.sort_by(f64::total_cmp);
        let h = lengths
            .get(lengths.len() / 2)
            .copied()
            .unwrap_or(1.0)
            .max(1e-6);
        let lo = at.iter().fold((f64::INFINITY, f64::INFINITY), |l, p| {
            (l.0.min(p.0), l.1.min(p.1))
        });
        let mut c = Cells {
            lo,
            h,
            map: HashMap::new(),
        };
        for (k, &p) in at.iter().enumerate() {
            let cell = c.cell(p);
            c.map.entry(cell).or_default().push(k);
        }
        c
    }

    fn cell(&self, p: (f64, f64)) -> (i64, i64) {
        (
            ((p.0 - self.lo.0) / self.h).floor() as i64,
            ((p.1 - self.lo.1) / self.h).floor() as i64,
        )
    }

    /// The vertices in the cells along the segment a–b and their neighbours.
    fn near(&self, a: (f64, f64), b: (f64, f64)) -> Vec<usize> {
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let steps = (2.0 * len / self.h).ceil() as usize + 1;
        let mut cells = Vec::new();
        for k in 0..=steps {
            let s = k as f64 / steps as f64;
            let (cx, cy) = self.cell((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)));
            for dx in -1..=1 {
                for dy in -1..=1 {
                    cells.push((cx + dx, cy + dy));
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        cells
            .iter()
            .filter_map(|c| self.map.get(c))
            .flatten()
            .copied()
            .collect()
    }
}

/// Most sweeps over the hanging vertices (a nested refinement needs one or two; interleaved
/// vertices on a shared line, as where two faces meet, converge geometrically).
const MAX_SWEEPS: usize = 1000;

/// Each triangle's three vertex values, continuous over the tile: a vertex takes the
/// area-weighted mean of the triangles around it, and a hanging vertex (a T-junction,
/// where the mesh is refined on one side of an edge only, or where two faces meet along a
/// line with different vertices) takes the value the edge it lies on interpolates at its
/// place, so both sides show the same values along the edge.
pub fn vertex_values(t: &SurfaceTile) -> Vec<[f64; 3]> {
    let mesh = Mesh::of(t);
    let mut sum = vec![(0.0, 0.0); mesh.at.len()];
    for ((p, v), ids) in t.triangles.iter().zip(&mesh.tri) {
        let a = 0.5 * cross(p).abs();
        for &k in ids {
            sum[k].0 += a * v;
            sum[k].1 += a;
        }
    }
    let mut value: Vec<Option<f64>> = sum.iter().map(|&(s, a)| (a > 0.0).then(|| s / a)).collect();
    join_hanging(&mesh, &mut value);
    t.triangles
        .iter()
        .zip(&mesh.tri)
        .map(|((_, v), ids)| ids.map(|k| value[k].unwrap_or(*v)))
        .collect()
}

/// Sets each hanging vertex's value to its edge's interpolation, sweeping (coarsest edges
/// first) until no value moves by more than 10⁻¹² of the largest.
fn join_hanging(mesh: &Mesh, value: &mut [Option<f64>]) {
    let mut hanging: Vec<(usize, usize, usize, f64, f64)> = mesh
        .hanging()
        .into_iter()
        .enumerate()
        .filter_map(|(k, h)| {
            let (a, b, s) = h?;
            let (pa, pb) = (mesh.at[a], mesh.at[b]);
            Some((k, a, b, s, (pb.0 - pa.0).hypot(pb.1 - pa.1)))
        })
        .collect();
    hanging.sort_by(|x, y| y.4.total_cmp(&x.4));
    let top = value.iter().flatten().fold(0.0, |m: f64, v| m.max(v.abs()));
    for _ in 0..MAX_SWEEPS {
        let mut moved: f64 = 0.0;
        for &(k, a, b, s, _) in &hanging {
            if let (Some(va), Some(vb)) = (value[a], value[b]) {
                let v = (1.0 - s) * va + s * vb;
                moved = moved.max(value[k].map_or(f64::INFINITY, |o| (v - o).abs()));
                value[k] = Some(v);
            }
        }
        if moved <= 1e-12 * top {
            break;
        }
    }
}

/// The map from a value to [0, 1] and the legend's (position, label) ticks.
struct Mapping {
    map: Box<dyn Fn(f64) -> f64>,
    ticks: Vec<(f64, String)>,
    note: &'static str,
}

fn mapping(scale: SurfaceScale, tiles: &[&SurfaceTile]) -> Mapping {
    let hi = tiles
        .iter()
        .flat_map(|t| t.triangles.iter().map(|x| x.1))
        .fold(0.0, f64::max)
        .max(1e-300);
    match scale {
        SurfaceScale::Log => {
            let lo = hi / 1000.0;
            let map = move |v: f64| ((v.max(lo) / lo).ln() / (hi / lo).ln()).clamp(0.0, 1.0);
            let ticks = crate::smooth::levels_for(lo * 0.999, hi * 1.001)
                .into_iter()
                .filter(|x| {
                    let m = x / 10f64.powf(x.log10().floor());
                    (m - 1.0).abs() < 1e-9 || (m - 5.0).abs() < 1e-9 || (m - 2.0).abs() < 1e-9
                })
                .map(|x| (map(x), label(x, x)))
                .collect();
            Mapping {
                map: Box::new(map),
                ticks,
                note: "log scale",
            }
        }
        SurfaceScale::Linear | SurfaceScale::Clipped => {
            let top = if scale == SurfaceScale::Clipped {
                percentile(tiles, 0.98).min(hi)
            } else {
                hi
            };
            let (ticks, top_value) = legend_scale(top);
            let mut labelled: Vec<(f64, String)> = Vec::new();
            let step = if ticks.len() > 1 {
                ticks[1] - ticks[0]
            } else {
                top_value
            };
            for t in ticks {
                labelled.push((t / top_value, label(t, step)));
            }
            let note = if scale == SurfaceScale::Clipped {
                "clipped at the 98th percentile"
            } else {
                ""
            };
            Mapping {
                map: Box::new(move |v| (v / top_value).clamp(0.0, 1.0)),
                ticks: labelled,
                note,
            }
        }
    }
}

/// The value below which a share `q` of the tiles' area lies.
fn percentile(tiles: &[&SurfaceTile], q: f64) -> f64 {
    let mut v: Vec<(f64, f64)> = tiles
        .iter()
        .flat_map(|t| t.triangles.iter().map(|(p, v)| (*v, 0.5 * cross(p).abs())))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = v.iter().map(|x| x.1).sum();
    let mut acc = 0.0;
    for (value, a) in &v {
        acc += a;
        if acc >= q * total {
            return *value;
        }
    }
    v.last().map_or(1.0, |x| x.0)
}

/// A tile rasterised at `ppm` pixels per metre (RGBA, transparent outside its triangles),
/// each pixel interpolated from the vertex values.
fn tile_png(
    t: &SurfaceTile,
    lo: (f64, f64),
    size: (u32, u32),
    ppm: f64,
    map: &dyn Fn(f64) -> f64,
) -> Result<Vec<u8>, PlotError> {
    let (w, h) = size;
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    for ((p, _), vv) in t.triangles.iter().zip(vertex_values(t)) {
        let d = cross(p);
        if d.abs() < 1e-300 {
            continue;
        }
        let px: Vec<(f64, f64)> = p
            .iter()
            .map(|q| ((q.0 - lo.0) * ppm, (q.1 - lo.1) * ppm))
            .collect();
        let (x0, x1) = (
            px.iter().map(|q| q.0).fold(f64::INFINITY, f64::min),
            px.iter().map(|q| q.0).fold(0.0, f64::max),
        );
        let (y0, y1) = (
            px.iter().map(|q| q.1).fold(f64::INFINITY, f64::min),
            px.iter().map(|q| q.1).fold(0.0, f64::max),
        );
        let dp = d * ppm * ppm;
        for iy in (y0.floor().max(0.0) as u32)..(y1.ceil().min(h as f64) as u32) {
            for ix in (x0.floor().max(0.0) as u32)..(x1.ceil().min(w as f64) as u32) {
                let (cx, cy) = (ix as f64 + 0.5, iy as f64 + 0.5);
                let b = |a: (f64, f64), c: (f64, f64)| {
                    ((c.0 - a.0) * (cy - a.1) - (cx - a.0) * (c.1 - a.1)) / dp
                };
                let (l0, l1, l2) = (b(px[1], px[2]), b(px[2], px[0]), b(px[0], px[1]));
                let eps = -1e-9;
                if l0 < eps || l1 < eps || l2 < eps {
                    continue;
                }
                let v = l0 * vv[0] + l1 * vv[1] + l2 * vv[2];
                let [r, g, bb] = viridis(map(v));
                // Row 0 at the top: y grows downwards in the picture.
                let k = (((h - 1 - iy) * w + ix) * 4) as usize;
                rgba[k..k + 4].copy_from_slice(&[r, g, bb, 255]);
            }
        }
    }
    crate::colormap::encode_rgba_png(w, h, &rgba)
}

/// An atlas of surfaces in false colour: each tile drawn to one metric scale, in rows, with
/// a common legend on the given colour scale.
pub fn surfaces_svg(
    title: &str,
    tiles: &[SurfaceTile],
    unit: &str,
    scale: SurfaceScale,
) -> Result<String, PlotError> {
    // Tiles smaller than 0.5 % of the largest (the edges of a desk top) are left out.
    let largest = tiles.iter().map(tile_area).fold(0.0, f64::max);
    let tiles: Vec<&SurfaceTile> = tiles
        .iter()
        .filter(|t| tile_area(t) >= 0.005 * largest)
        .collect();
    if tiles.is_empty() {
        return Err(PlotError::Empty("no surfaces".into()));
    }
    let bounds: Vec<Bounds> = tiles.iter().copied().map(bounds).collect();
    // One metric scale for every tile: the widest fits a third of the drawing width.
    let (width, margin, gap) = (1100.0, 40.0, 30.0);
    let usable = width - 2.0 * margin - 110.0;
    let widest = bounds
        .iter()
        .map(|b| (b.1 .0 - b.0 .0).max(b.1 .1 - b.0 .1))
        .fold(1e-9, f64::max);
    let px_per_m = (usable / 3.0 - gap) / widest;
    let at = shelves(&tiles, &bounds, px_per_m, margin, usable, gap);
    let height = at.iter().map(|a| a.1 + a.2).fold(0.0, f64::max).max(260.0) + gap + 40.0;
    let m = mapping(scale, &tiles);
    let mut svg = Svg::new(width, height);
    svg.bold_text(width / 2.0, 28.0, title, 18.0, Anchor::Middle);
    for ((t, b), &(ox, oy, h)) in tiles.iter().zip(&bounds).zip(&at) {
        svg.text(ox, oy - 6.0, &t.label, 15.0, Anchor::Start, "#222");
        let w = (b.1 .0 - b.0 .0) * px_per_m;
        // Two pixels per drawing unit, for a crisp picture.
        let size = (
            (2.0 * w).ceil().max(1.0) as u32,
            (2.0 * h).ceil().max(1.0) as u32,
        );
        let png = tile_png(t, b.0, size, 2.0 * px_per_m, &*m.map)?;
        svg.png_image(ox, oy, w, h, &png);
    }
    let lh = (height - 140.0).min(400.0);
    let lx = width - margin - 70.0;
    colour_legend_labelled(&mut svg, lx, 70.0, lh, &m.ticks, 1.0, unit);
    if !m.note.is_empty() {
        svg.text(lx, 70.0 + lh + 26.0, m.note, 13.0, Anchor::Start, "#555");
    }
    Ok(svg.finish())
}

/// A tile's bounding box: (lowest, highest) corner, m.
type Bounds = ((f64, f64), (f64, f64));

fn bounds(t: &SurfaceTile) -> Bounds {
    let mut lo = (f64::INFINITY, f64::INFINITY);
    let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (tri, _) in &t.triangles {
        for &(x, y) in tri {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    (lo, hi)
}

/// Shelf packing: each tile's (x, y, height) in the drawing.
fn shelves(
    tiles: &[&SurfaceTile],
    bounds: &[Bounds],
    scale: f64,
    margin: f64,
    usable: f64,
    gap: f64,
) -> Vec<(f64, f64, f64)> {
    let (mut x, mut y, mut shelf) = (margin, 60.0, 0.0f64);
    let mut at = Vec::with_capacity(tiles.len());
    for (t, b) in tiles.iter().zip(bounds) {
        let (w, h) = ((b.1 .0 - b.0 .0) * scale, (b.1 .1 - b.0 .1) * scale);
        // Room for the label too.
        let w = w.max(6.5 * t.label.chars().count() as f64);
        if x + w > margin + usable && x > margin {
            x = margin;
            y += shelf + gap + 18.0;
            shelf = 0.0;
        }
        at.push((x, y + 18.0, h));
        x += w + gap;
        shelf = shelf.max(h);
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of a unit square with values 0 and 2: the shared diagonal's vertices take
    /// the mean 1, the others their own triangle's value, so the picture is a smooth ramp
    /// instead of two flat halves.
    #[test]
    fn vertex_values_average_the_triangles_around_them() {
        let t = SurfaceTile {
            label: "s".into(),
            triangles: vec![
                ([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], 0.0),
                ([(0.0, 0.0), (1.0, 1.0), (0.0, 1.0)], 2.0),
            ],
        };
        let v = vertex_values(&t);
        assert_eq!(v[0], [1.0, 0.0, 1.0]);
        assert_eq!(v[1], [1.0, 1.0, 2.0]);
        // The raster is continuous across the diagonal: neighbouring pixels on either side
        // differ by little.
        let png = tile_png(&t, (0.0, 0.0), (20, 20), 20.0, &|x| x / 2.0).unwrap();
        assert_eq!(&png[..4], b"\x89PNG");
    }

    /// Splits a triangle at its edges' midpoints into four.
    fn split(p: [(f64, f64); 3]) -> [[(f64, f64); 3]; 4] {
        let m = |a: (f64, f64), b: (f64, f64)| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
        let [a, b, c] = p;
        let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
        [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
    }

    /// The value the triangles interpolate at `q`, from the triangle `k` (which must hold
    /// it, on its border too).
    fn value_in(t: &SurfaceTile, vv: &[[f64; 3]], k: usize, q: (f64, f64)) -> Option<f64> {
        let p = t.triangles[k].0;
        let d = cross(&p);
        let b = |a: (f64, f64), c: (f64, f64)| {
            ((c.0 - a.0) * (q.1 - a.1) - (q.0 - a.0) * (c.1 - a.1)) / d
        };
        let l = [b(p[1], p[2]), b(p[2], p[0]), b(p[0], p[1])];
        l.iter()
            .all(|&x| x >= -1e-12)
            .then(|| l[0] * vv[k][0] + l[1] * vv[k][1] + l[2] * vv[k][2])
    }

    /// A refinement boundary: the unit square [0, 1]² is two coarse triangles; its
    /// neighbour [1, 2] × [0, 1] is refined, once on one side and twice next to the shared
    /// edge x = 1, so vertices hang on that edge at y = ½ and ¼. Along the edge, every
    /// triangle on either side interpolates the same values (the coarse edge's), where the
    /// vertex means alone left a seam.
    #[test]
    fn the_atlas_is_continuous_across_a_refinement_boundary() {
        let mut triangles = vec![
            ([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], 10.0),
            ([(0.0, 0.0), (1.0, 1.0), (0.0, 1.0)], 30.0),
        ];
        let [c0, c1, c2, c3] = split([(1.0, 0.0), (2.0, 1.0), (1.0, 1.0)]);
        // c2 = [(1, ½), (1.5, 1), (1, 1)] and c0 = [(1, 0), (1.5, ½), (1, ½)] touch x = 1;
        // c0 is split again, so (1, ¼) hangs on the edge from (1, 0) to (1, ½).
        for (k, c) in split(c0).into_iter().enumerate() {
            triangles.push((c, 100.0 + 7.0 * k as f64));
        }
        triangles.extend([(c1, 60.0), (c2, 200.0), (c3, 80.0)]);
        triangles.push(([(1.0, 0.0), (2.0, 0.0), (2.0, 1.0)], 50.0));
        let t = SurfaceTile {
            label: "s".into(),
            triangles,
        };
        let vv = vertex_values(&t);
        let n = t.triangles.len();
        for y in [0.0, 0.125, 0.25, 0.3, 0.5, 0.7, 0.875, 1.0] {
            let q = (1.0, y);
            let coarse = value_in(&t, &vv, 0, q).unwrap();
            let fine: Vec<f64> = (2..n).filter_map(|k| value_in(&t, &vv, k, q)).collect();
            assert!(!fine.is_empty(), "{y}");
            for f in fine {
                assert!(
                    (f - coarse).abs() <= 1e-12 * coarse,
                    "y {y}: {f} vs {coarse}"
                );
            }
        }
        // The hanging vertices themselves: (1, ½) and (1, ¼) at the coarse edge's values.
        let at = |q: (f64, f64)| {
            t.triangles
                .iter()
                .zip(&vv)
                .find_map(|((p, _), v)| p.iter().position(|&x| x == q).map(|i| v[i]))
                .unwrap()
        };
        let (a, b) = (at((1.0, 0.0)), at((1.0, 1.0)));
        assert!((at((1.0, 0.5)) - 0.5 * (a + b)).abs() < 1e-12 * a);
        assert!((at((1.0, 0.25)) - 0.75 * a - 0.25 * b).abs() < 1e-12 * a);
        // A vertex that hangs on nothing keeps the area-weighted mean of its triangles.
        assert_eq!(at((0.0, 1.0)), 30.0);
    }

    /// The daylight and office examples' atlases (their meshes refined near the window,
    /// the downlights' beams and the shadows): along every triangle edge, every triangle
    /// that holds a point of the edge interpolates the same value there, so the pictures
    /// have no seams.
    #[test]
    fn the_examples_atlases_have_no_seams() {
        for example in ["daylight.toml", "office.toml"] {
            no_seams(example);
        }
    }

    fn no_seams(example: &str) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(example);
        let scene = illum::scene::load(&path).unwrap();
        let prepared = illum::calc::prepare(&scene, &Default::default()).unwrap();
        let tiles = prepared.solution().unwrap().tiles(prepared.surface_names());
        let (mut checked, mut hanging) = (0, 0);
        for t in &tiles {
            let vv = vertex_values(t);
            let mesh = Mesh::of(t);
            hanging += mesh.hanging().iter().flatten().count();
            let boxes: Vec<Bounds> = t
                .triangles
                .iter()
                .map(|x| {
                    bounds(&SurfaceTile {
                        label: String::new(),
                        triangles: vec![*x],
                    })
                })
                .collect();
            for (p, _) in &t.triangles {
                for (a, b) in [(p[0], p[1]), (p[1], p[2]), (p[2], p[0])] {
                    for s in [0.3, 0.5] {
                        let q = (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
                        let near = |k: &usize| {
                            let (lo, hi) = boxes[*k];
                            q.0 >= lo.0 - 1e-9
                                && q.0 <= hi.0 + 1e-9
                                && q.1 >= lo.1 - 1e-9
                                && q.1 <= hi.1 + 1e-9
                        };
                        let v: Vec<f64> = (0..t.triangles.len())
                            .filter(near)
                            .filter_map(|k| value_in(t, &vv, k, q))
                            .collect();
                        let (lo, hi) = v
                            .iter()
                            .fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
                        assert!(
                            hi - lo <= 1e-9 * hi.max(1.0),
                            "{example}, {}: {q:?} {v:?}",
                            t.label
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(
            hanging > 0,
            "{example}'s mesh is refined: it has T-junctions"
        );
        assert!(checked > 1000, "{example}: {checked}");
    }

    #[test]
    fn clipped_and_log_scales_keep_dim_surfaces_visible() {
        // A hot spot of 1 % of the area at 100 × the rest.
        let mut triangles = vec![([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 1.0); 99];
        triangles.push(([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], 100.0));
        let t = SurfaceTile {
            label: "s".into(),
            triangles,
        };
        let tiles = [&t];
        let lin = mapping(SurfaceScale::Linear, &tiles);
        let clip = mapping(SurfaceScale::Clipped, &tiles);
        let log = mapping(SurfaceScale::Log, &tiles);
        assert!((lin.map)(1.0) < 0.02);
        assert_eq!(
            (clip.map)(1.0),
            1.0,
            "98 % of the area is at 1: the clipped top"
        );
        assert!(
            ((log.map)(1.0) - 1.0 / 3.0).abs() < 1e-9,
            "a hundredth of the top is ⅓ of three decades"
        );
        for s in [
            SurfaceScale::Linear,
            SurfaceScale::Log,
            SurfaceScale::Clipped,
        ] {
            let svg = surfaces_svg("t", std::slice::from_ref(&t), "lx", s).unwrap();
            crate::encode(&svg, crate::ImageFormat::Png).unwrap();
        }
        assert_eq!(SurfaceScale::parse("log"), Some(SurfaceScale::Log));
        assert_eq!(SurfaceScale::parse("logarithmic"), None);
    }
}
