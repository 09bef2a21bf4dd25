//! Rig files (TOML, parsed as strictly as joint files): which BVH joints carry which limits,
//! and how each joint's BVH frame maps to its limit frame, q = P⁻¹ · R · C (README, "Motion
//! clips").

use super::bvh::Hierarchy;
use super::euler::ChannelOrder;
use crate::joint::Joint;
use crate::joint_file::{FileKind, Source};
use crate::{Error, Result};
use glam::{DMat3, DQuat, DVec3};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRig {
    joint: Spanned<Vec<Spanned<RawRigJoint>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRigJoint {
    bvh: Spanned<String>,
    limits: Spanned<String>,
    reference: Spanned<Vec<f64>>,
    limb: Option<Spanned<Vec<f64>>>,
    center: Option<Spanned<Vec<f64>>>,
}

/// A rig as written: each entry's limits loaded and vectors read, not yet bound to a clip.
pub struct Rig {
    text: String,
    name: String,
    entries: Vec<Entry>,
}

struct Entry {
    bvh: Spanned<String>,
    limits_name: String,
    limits: Joint,
    reference: (DVec3, std::ops::Range<usize>),
    limb: Option<(DVec3, std::ops::Range<usize>)>,
    center: Option<(DVec3, std::ops::Range<usize>)>,
}

/// A rigged joint bound to a clip: its limits, its rotation channels, and its frames.
#[derive(Clone)]
pub struct RiggedJoint {
    /// The BVH joint's name.
    pub bvh: String,
    /// The limits as the rig names them (a preset name or a joint file's path).
    pub limits_name: String,
    /// The limits.
    pub limits: Joint,
    /// The rotation channels' order.
    pub order: ChannelOrder,
    /// Where the rotation channels' values sit in a frame's values, in the listed order.
    pub value_index: [usize; 3],
    /// C = frame(limb, reference).
    child: DQuat,
    /// P = frame(center, reference).
    parent: DQuat,
}

impl RiggedJoint {
    /// The orientation in the limit's terms, q = P⁻¹ · R · C, of one frame's values.
    pub fn orientation(&self, frame: &[f64]) -> [f64; 4] {
        self.orientation_of(self.values(frame))
    }

    /// The orientation in the limit's terms of the rotation channels' values (degrees, listed
    /// order).
    pub fn orientation_of(&self, values: [f64; 3]) -> [f64; 4] {
        (self.parent.inverse() * self.order.rotation(values) * self.child).to_array()
    }

    /// The rotation channels' values (degrees, listed order) of the orientation `q` in the
    /// limit's terms, R = P · q · C⁻¹, nearest `previous`.
    pub fn channels(&self, q: [f64; 4], previous: [f64; 3]) -> [f64; 3] {
        let r = self.parent * DQuat::from_array(q) * self.child.inverse();
        self.order.angles(r, previous)
    }

    /// The rotation channels' values of one frame.
    pub fn values(&self, frame: &[f64]) -> [f64; 3] {
        self.value_index.map(|k| frame[k])
    }
}

/// The rotation whose columns are x′ = normalize(x − (x·ẑ)ẑ), ẑ × x′ and ẑ = normalize(z);
/// `None` when x is parallel to z.
fn frame(z: DVec3, x: DVec3) -> Option<DQuat> {
    let z = z.normalize();
    let x = (x - z * x.dot(z)).try_normalize().filter(|_| (x - z * x.dot(z)).length() > 1e-6 * x.length())?;
    Some(DQuat::from_mat3(&DMat3::from_cols(x, z.cross(x), z)))
}

impl Rig {
    /// Reads a rig file; joint files it names are found relative to it.
    pub fn load(path: &Path) -> Result<Rig> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Rig::parse(&text, &path.display().to_string(), path.parent().unwrap_or(Path::new("")))
    }

    /// Parses a rig; `name` labels errors, `dir` is where relative joint files are looked for.
    pub fn parse(text: &str, name: &str, dir: &Path) -> Result<Rig> {
        let src = Source { text, name, kind: FileKind::Rig };
        let raw: RawRig = toml::from_str(text).map_err(|e| src.toml_error(e))?;
        if raw.joint.get_ref().is_empty() {
            return Err(src.error(&raw.joint.span(), "joint", "the rig has no joints: add a [[joint]] table"));
        }
        let mut entries: Vec<Entry> = Vec::new();
        for item in raw.joint.into_inner() {
            let raw = item.into_inner();
            if let Some(earlier) = entries.iter().find(|e| e.bvh.get_ref() == raw.bvh.get_ref()) {
                let line = src.line(&earlier.bvh.span());
                return Err(src.error(
                    &raw.bvh.span(),
                    "joint.bvh",
                    format!("`{}` is rigged twice (also on line {line}): keep one entry", raw.bvh.get_ref()),
                ));
            }
            let limits_name = raw.limits.get_ref().clone();
            let limits = load_limits(&src, &raw.limits, dir)?;
            let vector = |v: &Spanned<Vec<f64>>, key: &str| -> Result<(DVec3, std::ops::Range<usize>)> {
                let [x, y, z] = src.array::<3>(v, key, "x, y, z")?;
                let d = DVec3::new(x, y, z);
                if d.length() < 1e-12 {
                    return Err(src.error(&v.span(), key, "the vector is zero: give a direction"));
                }
                Ok((d, v.span()))
            };
            entries.push(Entry {
                reference: vector(&raw.reference, "joint.reference")?,
                limb: raw.limb.as_ref().map(|v| vector(v, "joint.limb")).transpose()?,
                center: raw.center.as_ref().map(|v| vector(v, "joint.center")).transpose()?,
                bvh: raw.bvh,
                limits_name,
                limits,
            });
        }
        Ok(Rig { text: text.to_string(), name: name.to_string(), entries })
    }

    /// The rig's joints bound to a clip's hierarchy: each names a joint the clip has, with
    /// three rotation channels about different axes; the limb (by default the first child's
    /// offset) and the center are not parallel to the reference.
    pub fn bind(&self, hierarchy: &Hierarchy) -> Result<Vec<RiggedJoint>> {
        let src = Source { text: &self.text, name: &self.name, kind: FileKind::Rig };
        self.entries
            .iter()
            .map(|e| {
                let name = e.bvh.get_ref();
                let Some(joint) = hierarchy.joint(name) else {
                    let names: Vec<&str> = hierarchy.joints.iter().map(|j| j.name.as_str()).collect();
                    return Err(src.error(
                        &e.bvh.span(),
                        "joint.bvh",
                        format!("the clip has no joint `{name}` (its joints: {})", names.join(", ")),
                    ));
                };
                let Some((axes, value_index)) = joint.rotation_channels() else {
                    return Err(src.error(
                        &e.bvh.span(),
                        "joint.bvh",
                        format!(
                            "`{name}` has rotation channels {} in the clip: a rigged joint needs three, about x, y and z",
                            joint.rotation_order()
                        ),
                    ));
                };
                let (limb, limb_span) = match &e.limb {
                    Some((v, span)) => (*v, span.clone()),
                    None => match joint.first_child_offset.filter(|o| o.length() > 1e-12) {
                        Some(o) => (o, e.bvh.span()),
                        None => {
                            return Err(src.error(
                                &e.bvh.span(),
                                "joint.limb",
                                format!("`{name}` has no child with a non-zero OFFSET to point the limb: give `limb`"),
                            ));
                        }
                    },
                };
                let (center, center_span) = e.center.clone().unwrap_or((limb, limb_span.clone()));
                let reference = &e.reference.0;
                let parallel = |key: &str, span: &std::ops::Range<usize>| {
                    src.error(
                        span,
                        key,
                        format!("`reference` {reference} is parallel to `{}`: give a reference at an angle to it", key.trim_start_matches("joint.")),
                    )
                };
                let child = frame(limb, *reference).ok_or_else(|| parallel("joint.limb", &limb_span))?;
                let parent = frame(center, *reference).ok_or_else(|| parallel("joint.center", &center_span))?;
                Ok(RiggedJoint {
                    bvh: name.clone(),
                    limits_name: e.limits_name.clone(),
                    limits: e.limits.clone(),
                    order: ChannelOrder(axes),
                    value_index,
                    child,
                    parent,
                })
            })
            .collect()
    }
}

/// A preset, or a joint file relative to the rig's directory.
fn load_limits(src: &Source, name: &Spanned<String>, dir: &Path) -> Result<Joint> {
    let text = name.get_ref();
    if crate::presets::source(text).is_some() {
        return Joint::load(text);
    }
    let path = dir.join(text);
    if !path.is_file() {
        return Err(src.error(
            &name.span(),
            "joint.limits",
            format!(
                "no preset or joint file `{text}` (looked for {}; presets: {})",
                path.display(),
                crate::presets::names().join(", ")
            ),
        ));
    }
    Joint::load(&path.display().to_string())
}
