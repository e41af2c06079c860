//! Messages of scene errors (issue 22): a key given in the wrong table is pointed to the
//! table that takes it, under its own name or the name it is another word for.

use illum::scene::{parse, scene_key, SceneError};
use std::path::Path;

fn error(text: &str) -> SceneError {
    parse(text, Path::new("t.toml"), Path::new(".")).unwrap_err()
}

const ROOM: &str = "[[room]]\nfloor = [[0, 0], [1, 0], [1, 1]]\nheight = 2\nreflectance = { floor = 0.1, walls = 0.1, ceiling = 0.1 }\n";

#[test]
fn a_key_of_another_table_is_pointed_to() {
    let e = error(&format!("{ROOM}maintenance_factor = 0.8\n"));
    assert_eq!((e.line, scene_key(&e)), (5, "maintenance_factor"), "{e}");
    assert!(
        e.message
            .contains("('maintenance_factor' is a key of [[light]] and [[array]])"),
        "{e}"
    );
    let e = error("[[grid]]\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\ntolerance = 0.01\n");
    assert!(
        e.message.contains("('tolerance' is a key of [calc])"),
        "{e}"
    );
    let e = error("[calc]\nspacing = 0.1\n");
    assert!(
        e.message
            .contains("('spacing' is a key of [[array]], [[grid]] and a room's workplane)"),
        "{e}"
    );
    let e = error(&format!(
        "{ROOM}workplane = {{ height = 0.8, spacing = 0.5, edge1 = [1, 0, 0] }}\n"
    ));
    assert!(
        e.message
            .contains("('edge1' is a key of [[light]], [[array]], [[observer]], [[grid]], [[task]] and [[anti_panic]])"),
        "{e}"
    );
    // A known other name of a key the table takes: suggested, not sent elsewhere.
    let e = error(&format!("{ROOM}reflectivity = 0.5\n"));
    assert!(
        e.message.contains("(did you mean 'reflectance'?); allowed"),
        "{e}"
    );
    // A key no table has: no pointer.
    let e = error("[calc]\nfoo = 1\n");
    assert!(!e.message.contains(" is a key of"), "{e}");
}

/// A named table is named in its messages, after its number (`[[box]] #1` said nothing of
/// which box was meant); a room's sub-tables follow its label with a colon (`[[room]]
/// 'office' reflectance: floor` ran the two together); an unnamed table keeps its number.
#[test]
fn named_tables_are_named_with_their_number() {
    let field = |text: &str| error(text).field;
    let desk = "[[box]]\nname = \"desk\"\nmin = [0, 0, 0]\nmax = [1, 1, -1]\n";
    assert_eq!(field(desk), "[[box]] #1 'desk': max");
    let unnamed = "[[box]]\nmin = [0, 0, 0]\nmax = [1, 1, -1]\n";
    assert_eq!(field(unnamed), "[[box]] #1: max");
    let room = "[[room]]\nname = \"office\"\nfloor = [[0, 0], [4, 0], [4, 3], [0, 3]]\nheight = 3\nreflectance = { floor = 1.2, walls = 0.5, ceiling = 0.7 }\n";
    assert_eq!(field(room), "[[room]] #1 'office': reflectance: floor");
    let e = error(
        &room
            .replace("floor = 1.2", "floor = 0.2")
            .replace("height = 3", "height = -3"),
    );
    assert_eq!(e.field, "[[room]] #1 'office': height", "{e}");
    let point = "[[point]]\nname = \"eye\"\nposition = [0, 0, 0]\nnormal = [1, 0, 0]\nkind = \"cylindrical\"\n";
    assert_eq!(field(point), "[[point]] #1 'eye': normal");
    let lamp = "[[light]]\nname = \"lamp\"\ntype = \"disk\"\ncenter = [0, 0, 3]\nnormal = [0, 0, -1]\nradius = -1\nflux_lm = 100\n";
    assert_eq!(field(lamp), "[[light]] #1 'lamp' (disk): radius");
}

/// `[annual]` messages: a range in words as the docs give it ("at least 0 and below 1", not
/// "[0, 1)"), and `patch_direct_points = 3.0` names the values it takes, "adaptive" included
/// (it said "must be a whole number").
#[test]
fn annual_ranges_and_the_patch_rule_are_worded_as_the_docs() {
    let annual = |line: &str| {
        error(&format!(
            "[[point]]\nposition = [0, 0, 0]\n[annual]\n{line}\n"
        ))
    };
    let e = annual("ground_reflectance = 1.0");
    assert_eq!(e.message, "must be at least 0 and below 1, found 1", "{e}");
    let e = annual("occupied_end_h = 25");
    assert_eq!(
        e.message, "must be at least 0 and at most 24, found 25",
        "{e}"
    );
    for (value, found) in [("3.0", "float 3.0"), ("true", "boolean true"), ("2", "2")] {
        let e = annual(&format!("patch_direct_points = {value}"));
        assert_eq!(
            e.message,
            format!("must be 1, 3 or \"adaptive\", found {found}"),
            "{e}"
        );
    }
}
