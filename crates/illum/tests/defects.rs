//! Regressions of the defects that earlier reviews noticed and left (each test fails on the
//! code before its fix): shadow rays at huge coordinates, unbounded OBJ vertices, a light of
//! 0 cd, negative lamp lumens, a `TILT=` link out of the luminaire's folder, surfaces, boxes
//! and meshes placed far from the origin.

use glam::DVec3;
use illum::geometry::bvh::Triangle;
use illum::photometry::{ies, Luminaire};
use illum::shadow::Occluders;
use std::path::Path;

/// A square of half-side `h` at height `z` as two triangles.
fn square(h: f64, z: f64) -> Vec<Triangle> {
    let (a, b, c, d) = (
        DVec3::new(-h, -h, z),
        DVec3::new(h, -h, z),
        DVec3::new(h, h, z),
        DVec3::new(-h, h, z),
    );
    vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]
}

/// Shadow rays' offset follows the coordinates' rounding, not the scene's size: an opaque
/// square spanning ±2·10⁸ m, 1 mm above a receiver, blocks a light above it (with ε =
/// 10⁻⁹ × the diagonal, 0.57 m, the ray started above the square and the light leaked
/// through), and a receiver lying on the square's top is not shadowed by it, near the origin
/// and near its far corner.
#[test]
fn occluders_at_huge_coordinates_shadow_and_do_not_self_shadow() {
    let occ = Occluders::new(square(2e8, 1e-3));
    let light = DVec3::new(0.0, 0.0, 10.0);
    assert!(occ.epsilon() < 1e-3, "ε = {} m", occ.epsilon());
    assert!(occ.blocked(DVec3::ZERO, DVec3::Z, light));
    assert!(occ.blocked_towards(DVec3::ZERO, DVec3::Z, DVec3::Z));
    for p in [DVec3::new(0.0, 0.0, 1e-3), DVec3::new(1.9e8, -1.9e8, 1e-3)] {
        assert!(
            !occ.blocked(p, DVec3::Z, p + DVec3::new(3.0, 4.0, 10.0)),
            "{p}"
        );
        assert!(
            !occ.blocked_towards(p, DVec3::Z, DVec3::new(0.3, 0.1, 1.0)),
            "{p}"
        );
    }
    // A scene of ordinary size keeps its tolerance: 10⁻⁹ × the diagonal.
    let small = Occluders::new(square(5.0, 3.0));
    assert!((small.epsilon() / (1e-9 * 200f64.sqrt()) - 1.0).abs() < 1e-12);
}

const GOOD_IES: &str = "IESNA:LM-63-2002\n[TEST] x\n[TESTLAB] x\n[ISSUEDATE] x\n[MANUFAC] x\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 80 10\n";

fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("illum-defects-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn parse_ies(text: &str) -> Result<Luminaire, illum::photometry::PhotometryError> {
    ies::parse(text.as_bytes(), Path::new("t.ies"), None)
}

/// LM-63: lumens per lamp −1 marks absolute photometry; other negative values (−1e308 was
/// read as absolute photometry, with a warning) are an error at their line and field.
#[test]
fn negative_lamp_lumens_other_than_minus_one_are_an_error() {
    let abs = parse_ies(&GOOD_IES.replace("1 1000 1 3", "1 -1 1 3")).unwrap();
    assert!(abs.absolute);
    for v in ["-1e308", "-1000", "-0.5"] {
        let e = parse_ies(&GOOD_IES.replace("1 1000 1 3", &format!("1 {v} 1 3"))).unwrap_err();
        assert_eq!(
            (e.error.line, e.error.field.as_str()),
            (7, "lumens per lamp"),
            "{e}"
        );
        assert!(e.error.message.contains("only −1"), "{e}");
        // Printed short (1e308 in full has 309 digits).
        assert!(e.error.message.len() < 100, "{e}");
    }
}

/// A luminaire file of 0 cd everywhere, and a scene light of 0 cd, are read with a warning.
#[test]
fn a_light_of_zero_candela_is_warned_about() {
    let l = parse_ies(&GOOD_IES.replace("100 80 10", "0 0 0")).unwrap();
    let w = l
        .warnings
        .iter()
        .find(|w| w.message.contains("emits no light"));
    let w = w.unwrap_or_else(|| panic!("{:?}", l.warnings));
    assert_eq!((w.line, w.field.as_str()), (11, "candela values"));
    assert!(!parse_ies(GOOD_IES)
        .unwrap()
        .warnings
        .iter()
        .any(|w| w.message.contains("emits no light")));
    // EULUMDAT: the isym3 fixture with every intensity (lines 55 to 74) set to 0.
    let ldt = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/isym3.ldt");
    let text = std::fs::read_to_string(ldt).unwrap();
    let zeroed: Vec<&str> = text
        .lines()
        .enumerate()
        .map(|(i, l)| if i >= 54 { "0" } else { l })
        .collect();
    let l =
        illum::photometry::ldt::parse(zeroed.join("\n").as_bytes(), Path::new("t.ldt")).unwrap();
    let w = l
        .warnings
        .iter()
        .find(|w| w.message.contains("emits no light"));
    let w = w.unwrap_or_else(|| panic!("{:?}", l.warnings));
    assert_eq!((w.line, w.field.as_str()), (55, "intensities"));
    // A scene's point light of 0 cd.
    let scene = |cd: &str| {
        let t = format!("[[light]]\nname = \"dark\"\ntype = \"point\"\nposition = [0, 0, 3]\nintensity_cd = {cd}\n\n[[point]]\nposition = [0, 0, 0]\n");
        illum::scene::parse(&t, Path::new("s.toml"), Path::new(".")).unwrap()
    };
    let s = scene("0");
    assert!(
        s.warnings
            .iter()
            .any(|w| w.starts_with("dark: emits no light")),
        "{:?}",
        s.warnings
    );
    assert!(!scene("1")
        .warnings
        .iter()
        .any(|w| w.contains("emits no light")));
}

/// `TILT=<name>` that is a symbolic link is followed only to a file inside the photometric
/// file's folder; a link out of it is a warning (naming no contents) and no tilt factors.
#[cfg(unix)]
#[test]
fn tilt_links_out_of_the_luminaires_folder_are_not_followed() {
    let d = tmpdir("tilt-link");
    let (inside, outside) = (d.join("lum"), d.join("elsewhere"));
    std::fs::create_dir_all(inside.join("sub")).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    let table = "1\n3\n0 45 90\n1 0.8 0.6\n";
    std::fs::write(outside.join("lamp.tlt"), table).unwrap();
    std::fs::write(inside.join("sub/lamp.tlt"), table).unwrap();
    std::os::unix::fs::symlink(outside.join("lamp.tlt"), inside.join("out.tlt")).unwrap();
    std::os::unix::fs::symlink("sub/lamp.tlt", inside.join("in.tlt")).unwrap();
    std::os::unix::fs::symlink("../elsewhere/lamp.tlt", inside.join("up.tlt")).unwrap();
    let read = |tilt: &str| {
        let p = inside.join("l.ies");
        std::fs::write(&p, GOOD_IES.replace("TILT=NONE", &format!("TILT={tilt}"))).unwrap();
        Luminaire::read(&p).unwrap()
    };
    let l = read("in.tlt");
    assert!((l.tilt.unwrap().factor_at(22.5) - 0.9).abs() < 1e-12);
    for tilt in ["out.tlt", "up.tlt"] {
        let l = read(tilt);
        assert!(l.tilt.is_none(), "{tilt}");
        let all: String = l.warnings.iter().map(|w| w.to_string()).collect();
        assert!(
            all.contains("outside the photometric file's folder"),
            "{tilt}: {all}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// OBJ vertices are held to ±10⁹ in the file (the vertex's line is named) and once placed by
/// the `[[mesh]]` table's `scale` and `translate` (its `file` key's line is named).
#[test]
fn obj_vertices_beyond_the_coordinate_bound_are_errors_with_their_line() {
    let d = tmpdir("obj");
    let obj = |name: &str, far: &str| {
        let text = format!("v 0 0 0\nv {far} 0 0\nv 0 1 0\nf 1 2 3\n");
        std::fs::write(d.join(name), text).unwrap();
    };
    obj("huge.obj", "2e9");
    obj("big.obj", "1e8");
    let e = illum::geometry::obj::read(&d.join("huge.obj")).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (2, "v"), "{e}");
    assert!(e.message.contains("x coordinate 2e9 is beyond ±1e9"), "{e}");
    let scene = |scale: &str| {
        let t = format!("[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nintensity_cd = 100\n\n[[point]]\nposition = [0, 0, 0]\n\n[[mesh]]\nname = \"m\"\nfile = \"big.obj\"\nscale = {scale}\n");
        std::fs::write(d.join("s.toml"), t).unwrap();
        illum::scene::load(&d.join("s.toml"))
    };
    let placed = scene("1").unwrap();
    assert_eq!(placed.surfaces.len(), 1);
    assert_eq!(placed.surfaces[0].faces.len(), 1, "{:?}", placed.warnings);
    let e = scene("100").unwrap_err();
    assert_eq!(
        (e.line, e.field.as_str()),
        (11, "[[mesh]] #1 'm': file"),
        "{e}"
    );
    assert!(e.message.contains("beyond ±1e9 m"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

const CUBE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

/// A point light above a 1 m² square and a tilted 1 m² `[[surface]]`, a 1 m `[[box]]` and a
/// 1 m OBJ cube, all shifted by `o` metres in x and y; four points: one in each occluder's
/// shadow and one in the open. Returns (faces per surface, illuminance per point in lx).
fn far_scene(d: &Path, o: f64) -> (Vec<usize>, Vec<f64>) {
    let x = |v: f64| o + v;
    let text = format!(
        "[[light]]\ntype = \"point\"\nposition = [{}, {}, 3]\nintensity_cd = 1000\n\n\
         [[surface]]\nname = \"square\"\nvertices = [[{}, {}, 0], [{}, {}, 0], [{}, {}, 0], [{}, {}, 0]]\n\n\
         [[surface]]\nname = \"tilt\"\nvertices = [[{}, {}, 0], [{}, {}, 0], [{}, {}, 1], [{}, {}, 1]]\n\n\
         [[box]]\nname = \"box\"\nmin = [{}, {}, 1]\nmax = [{}, {}, 2]\n\n\
         [[mesh]]\nname = \"cube\"\nfile = \"cube.obj\"\ntranslate = [{}, {}, 0]\n\n\
         [[point]]\nname = \"box shadow\"\nposition = [{}, {}, 0]\n\n\
         [[point]]\nname = \"cube shadow\"\nposition = [{}, {}, 0]\n\n\
         [[point]]\nname = \"tilt shadow\"\nposition = [{}, {}, 0.2]\n\n\
         [[point]]\nname = \"open\"\nposition = [{}, {}, 0]\n",
        x(2.0), x(2.0),
        x(5.0), x(5.0), x(6.0), x(5.0), x(6.0), x(6.0), x(5.0), x(6.0),
        x(0.0), x(3.0), x(1.0), x(3.0), x(1.0), x(3.3), x(0.0), x(3.3),
        x(0.5), x(0.5), x(1.5), x(1.5),
        x(3.0), x(0.5),
        x(0.7), x(0.7),
        x(4.2), x(1.0),
        x(0.5), x(3.6),
        x(2.0), x(3.0),
    );
    std::fs::write(d.join("far.toml"), text).unwrap();
    let sc =
        illum::scene::load(&d.join("far.toml")).unwrap_or_else(|e| panic!("offset {o:e}: {e}"));
    let faces = sc.surfaces.iter().map(|s| s.faces.len()).collect();
    let r = illum::calc::run(&sc, &illum::calc::Options::default()).unwrap();
    (faces, r.points.iter().map(|p| p.value).collect())
}

/// Normals, areas and planarity are taken relative to a vertex, so that at offsets of 10⁷ and
/// 10⁸ m (the documented bound is ±10⁹ m) a tilted 1 m² surface is still planar, a 1 m² square
/// and a 1 m box still have area, and a 1 m OBJ cube keeps all 12 triangles (with absolute
/// coordinates Newell's sum cancelled: "not planar" at 10⁷, "zero area" at 10⁸, 4 of 12
/// triangles dropped). The illuminance of a 1000 cd point light is the same as at the
/// origin: E = I·cos θ/d² in the open and exactly 0 in each occluder's shadow.
#[test]
fn surfaces_boxes_and_meshes_far_from_the_origin_keep_their_faces_and_shadows() {
    let d = tmpdir("far");
    std::fs::write(d.join("cube.obj"), CUBE_OBJ).unwrap();
    let (faces0, e0) = far_scene(&d, 0.0);
    assert_eq!(faces0, vec![6, 12, 1, 1]); // boxes, meshes, surfaces
                                           // Open point: 1 m sideways, 3 m below the light.
    let open = 1000.0 * 3.0 / 10f64.powf(1.5);
    assert!((e0[3] / open - 1.0).abs() < 1e-12, "{e0:?}");
    assert_eq!(&e0[..3], &[0.0, 0.0, 0.0]);
    for o in [1e7, 1e8] {
        let (faces, e) = far_scene(&d, o);
        assert_eq!(faces, faces0, "offset {o:e}");
        for (a, b) in e.iter().zip(&e0) {
            assert!(
                (a - b).abs() <= 1e-6 * open,
                "offset {o:e}: {e:?} vs {e0:?}"
            );
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}
