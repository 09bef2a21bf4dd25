//! Built-in joint definitions, usable by name wherever a joint file is accepted.

const PRESETS: &[(&str, &str)] = &[
    ("shoulder", include_str!("../presets/shoulder.toml")),
    ("shoulder-polygon", include_str!("../presets/shoulder-polygon.toml")),
    ("shoulder-varying-twist", include_str!("../presets/shoulder-varying-twist.toml")),
    ("hip", include_str!("../presets/hip.toml")),
];

/// The preset names.
pub fn names() -> Vec<&'static str> {
    PRESETS.iter().map(|p| p.0).collect()
}

/// A preset's TOML source.
pub fn source(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|p| p.0 == name).map(|p| p.1)
}
