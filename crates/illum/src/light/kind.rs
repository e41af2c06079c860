//! [`LightKind`]: the type of a light, by the name scene files give it (`type = "disk"`).

use std::fmt;
use std::str::FromStr;

/// Defines `LightKind` from one line per type: the variant, its scene name and a doc line.
macro_rules! light_kinds {
    ($($(#[doc = $doc:literal])* $variant:ident = $name:literal,)*) => {
        /// The type of a light, as named in scene files (`type = "disk"`). [`Display`](fmt::Display)
        /// and [`FromStr`] use that name, serde the same lower-case name.
        ///
        /// ```
        /// use illum::light::LightKind;
        /// let k: LightKind = "uberlight".parse().unwrap();
        /// assert_eq!(k, LightKind::Uberlight);
        /// assert_eq!(k.to_string(), "uberlight");
        /// assert!("laser".parse::<LightKind>().is_err());
        /// ```
        #[derive(
            Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord,
            serde::Serialize, serde::Deserialize,
        )]
        #[serde(rename_all = "lowercase")]
        pub enum LightKind {
            $($(#[doc = $doc])* $variant,)*
        }

        impl LightKind {
            /// Every kind, in the order of the scene documentation.
            pub const ALL: &'static [LightKind] = &[$(LightKind::$variant,)*];

            /// The scene type name: "point", "disk", …
            pub fn name(self) -> &'static str {
                match self {
                    $(LightKind::$variant => $name,)*
                }
            }
        }
    };
}

light_kinds! {
    /// Isotropic point source (`PointLight`).
    Point = "point",
    /// Warn spotlight (`SpotLight`).
    Spot = "spot",
    /// Cone spot with a smooth edge (`ConeLight`).
    Cone = "cone",
    /// Measured photometry, IES or EULUMDAT (`LuminaireLight`).
    Luminaire = "luminaire",
    /// Barzel's UberLight (`UberLight`).
    Uberlight = "uberlight",
    /// Distant source (`DirectionalLight`).
    Directional = "directional",
    /// Uniform Lambertian disk (`DiskLight`).
    Disk = "disk",
    /// Uniform Lambertian sphere (`SphereLight`).
    Sphere = "sphere",
    /// Uniform Lambertian rectangle (`PolygonLight::rectangle`).
    Rectangle = "rectangle",
    /// Uniform Lambertian planar polygon (`PolygonLight`).
    Polygon = "polygon",
    /// Uniform Lambertian tube (`TubeLight`).
    Tube = "tube",
    /// The sun as a disk (`SunLight`).
    Sun = "sun",
    /// A sky luminance distribution (`SkyLight`).
    Sky = "sky",
}

impl fmt::Display for LightKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no [`LightKind`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown light type '{name}'{}: expected one of {}", did_you_mean(.name), LightKind::ALL.iter().map(|k| k.name()).collect::<Vec<_>>().join(", "))]
pub struct UnknownLightKind {
    /// The name given.
    pub name: String,
}

/// " (did you mean 'rectangle'?)" for the type `name` most probably meant, as the scene's
/// keys are hinted, or nothing.
fn did_you_mean(name: &str) -> String {
    let names: Vec<&str> = LightKind::ALL.iter().map(|k| k.name()).collect();
    crate::scene::value::suggest(name, &names)
        .map(|k| format!(" (did you mean '{k}'?)"))
        .unwrap_or_default()
}

impl FromStr for LightKind {
    type Err = UnknownLightKind;

    fn from_str(s: &str) -> Result<LightKind, UnknownLightKind> {
        LightKind::ALL
            .iter()
            .copied()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownLightKind { name: s.into() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_serde_uses_them() {
        for &k in LightKind::ALL {
            assert_eq!(k.name().parse::<LightKind>(), Ok(k));
            assert_eq!(
                serde_json::to_string(&k).unwrap(),
                format!("\"{}\"", k.name())
            );
            let back: LightKind = serde_json::from_str(&format!("\"{k}\"")).unwrap();
            assert_eq!(back, k);
        }
        let e = "Point".parse::<LightKind>().unwrap_err();
        assert!(e.to_string().starts_with(
            "unknown light type 'Point' (did you mean 'point'?): expected one of point, spot"
        ));
        let e = "rectangel".parse::<LightKind>().unwrap_err().to_string();
        assert!(
            e.starts_with("unknown light type 'rectangel' (did you mean 'rectangle'?)"),
            "{e}"
        );
        let e = "laser".parse::<LightKind>().unwrap_err().to_string();
        assert!(
            e.starts_with("unknown light type 'laser': expected one of"),
            "{e}"
        );
    }
}
