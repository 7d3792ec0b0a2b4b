//! A scene's rigid bodies and attachments: Rapier's rigid bodies, coupled to the soft bodies
//! through `softbody-rapier` (native builds; the web build reads them and says it cannot run
//! them yet).

use softbody::Dim;
use softbody_rapier::{RigidBodyDesc, RigidKind, RigidShape, RigidState};

use crate::convert::to_point;
#[cfg(not(target_arch = "wasm32"))]
use crate::dims::SceneDim;
use crate::error::SceneError;
use crate::physics::{number, only_fields};
use crate::spec::{
    AttachmentSpec, Coords, Heights, RigidBodySpec, RigidShapeSpec, SceneSpec, Spin,
};

/// The most rigid bodies a scene may have.
pub const MAX_RIGID_BODIES: usize = 100_000;

/// The rigid bodies and attachments of a scene, as described (the Rapier world is made from them
/// for each run: [`SceneOf::coupling`](crate::SceneOf::coupling)).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneRigid<D: Dim> {
    /// The rigid bodies, in the file's order.
    pub bodies: Vec<RigidBodyDesc>,
    /// The attachments, in the file's order.
    pub attachments: Vec<AttachmentDesc<D>>,
}

impl<D: Dim> SceneRigid<D> {
    /// Whether the scene has neither rigid bodies nor attachments.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty() && self.attachments.is_empty()
    }
}

/// An attachment as described.
#[derive(Clone, Debug, PartialEq)]
pub struct AttachmentDesc<D: Dim> {
    /// The soft body's index.
    pub body: usize,
    /// The particles within `radius` of this point are held.
    pub at: D::Vector,
    /// World units.
    pub radius: f32,
    /// The rigid body's index, or `None` for a pin in place.
    pub rigid_body: Option<usize>,
    /// The fraction of the gap closed per reference step of 1/60 s.
    pub stiffness: f32,
}

/// The numbers of a point.
fn numbers<D: Dim>(p: &Coords, at: &str) -> Result<Vec<f32>, SceneError> {
    let v = to_point::<D>(p, at)?;
    Ok((0..D::N).map(|k| D::component(v, k)).collect())
}

/// A finite number of the file, or its default.
fn value(v: Option<f64>, default: f32, at: &str) -> Result<f32, SceneError> {
    match v {
        None => Ok(default),
        Some(v) if v.is_finite() && v.abs() < 1e30 => Ok(v as f32),
        Some(v) => Err(SceneError::at(at, format!("{v} is not a finite number"))),
    }
}

/// The shape of a rigid body.
fn shape<D: Dim>(spec: &RigidShapeSpec, at: &str) -> Result<RigidShape, SceneError> {
    let allowed: &[&str] = match spec.kind.as_str() {
        "circle" | "ball" => &["radius"],
        "box" => &["half_extents"],
        "capsule" => &["half_length", "radius"],
        "polygon" | "convex" => &["vertices"],
        "trimesh" => &["vertices", "triangles"],
        "heightfield" => &["heights", "scale"],
        other => {
            return Err(SceneError::at(
                format!("{at}.type"),
                format!(
                    "unknown shape {other:?} (known: circle, box, capsule, polygon, convex, trimesh, heightfield)"
                ),
            ));
        }
    };
    only_fields(
        &format!("a {}", spec.kind),
        at,
        allowed,
        &[
            ("radius", spec.radius.is_some()),
            ("half_extents", spec.half_extents.is_some()),
            ("half_length", spec.half_length.is_some()),
            ("vertices", spec.vertices.is_some()),
            ("triangles", spec.triangles.is_some()),
            ("heights", spec.heights.is_some()),
            ("scale", spec.scale.is_some()),
        ],
    )?;
    let what = spec.kind.as_str();
    let needs = |field: &str| {
        SceneError::at(
            format!("{at}.{field}"),
            format!("a {what} needs this field"),
        )
    };
    let vertices = || -> Result<Vec<Vec<f32>>, SceneError> {
        let v = spec.vertices.as_ref().ok_or_else(|| needs("vertices"))?;
        if v.len() > softbody_rapier::MAX_SHAPE_POINTS {
            return Err(SceneError::at(
                format!("{at}.vertices"),
                format!(
                    "{} points, over the limit of {}",
                    v.len(),
                    softbody_rapier::MAX_SHAPE_POINTS
                ),
            ));
        }
        v.iter()
            .enumerate()
            .map(|(i, p)| numbers::<D>(p, &format!("{at}.vertices[{i}]")))
            .collect()
    };
    Ok(match what {
        "circle" | "ball" => RigidShape::Ball {
            radius: number(spec.radius, &format!("{at}.radius"), what)?,
        },
        "box" => RigidShape::Cuboid {
            half: numbers::<D>(
                spec.half_extents
                    .as_ref()
                    .ok_or_else(|| needs("half_extents"))?,
                &format!("{at}.half_extents"),
            )?,
        },
        "capsule" => RigidShape::Capsule {
            half_length: number(spec.half_length, &format!("{at}.half_length"), what)?,
            radius: number(spec.radius, &format!("{at}.radius"), what)?,
        },
        "polygon" | "convex" => RigidShape::Convex {
            points: vertices()?,
        },
        "trimesh" => RigidShape::Trimesh {
            vertices: vertices()?,
            triangles: spec.triangles.clone().ok_or_else(|| needs("triangles"))?,
        },
        _ => {
            let heights = match spec.heights.as_ref().ok_or_else(|| needs("heights"))? {
                Heights::Row(row) => vec![row.clone()],
                Heights::Grid(rows) => rows.clone(),
            };
            let mut out = Vec::with_capacity(heights.len());
            for (i, row) in heights.iter().enumerate() {
                let mut r = Vec::with_capacity(row.len());
                for (j, &h) in row.iter().enumerate() {
                    r.push(value(Some(h), 0.0, &format!("{at}.heights[{i}][{j}]"))?);
                }
                out.push(r);
            }
            RigidShape::Heightfield {
                heights: out,
                scale: numbers::<D>(
                    spec.scale.as_ref().ok_or_else(|| needs("scale"))?,
                    &format!("{at}.scale"),
                )?,
            }
        }
    })
}

/// One rigid body's description.
fn body<D: Dim>(spec: &RigidBodySpec, at: &str) -> Result<RigidBodyDesc, SceneError> {
    let kind = match spec.kind.as_deref().unwrap_or("dynamic") {
        "dynamic" => RigidKind::Dynamic,
        "fixed" => RigidKind::Fixed,
        "kinematic" => RigidKind::Kinematic,
        other => {
            return Err(SceneError::at(
                format!("{at}.type"),
                format!("unknown rigid body type {other:?} (known: dynamic, fixed, kinematic)"),
            ));
        }
    };
    let mut desc = RigidBodyDesc::new(kind, shape::<D>(&spec.shape, &format!("{at}.shape"))?, D::N);
    if let Some(p) = &spec.position {
        desc.position = numbers::<D>(p, &format!("{at}.position"))?;
    }
    if let Some(v) = &spec.velocity {
        desc.velocity = numbers::<D>(v, &format!("{at}.velocity"))?;
    }
    match (D::N, spec.angle, spec.rotation) {
        (2, Some(a), None) => desc.rotation = vec![value(Some(a), 0.0, &format!("{at}.angle"))?],
        (2, _, Some(_)) => {
            return Err(SceneError::at(
                format!("{at}.rotation"),
                "a 2D rigid body turns by `angle` (radians); `rotation` is a 3D quaternion",
            ));
        }
        (3, Some(_), _) => {
            return Err(SceneError::at(
                format!("{at}.angle"),
                "a 3D rigid body's orientation is `rotation`, a quaternion [x, y, z, w]",
            ));
        }
        (3, None, Some(q)) => {
            desc.rotation = q
                .iter()
                .enumerate()
                .map(|(k, &c)| value(Some(c), 0.0, &format!("{at}.rotation[{k}]")))
                .collect::<Result<_, _>>()?;
        }
        _ => {}
    }
    match (D::N, spec.angular_velocity) {
        (_, None) => {}
        (2, Some(Spin::About(w))) => {
            desc.angular_velocity = vec![value(Some(w), 0.0, &format!("{at}.angular_velocity"))?];
        }
        (3, Some(Spin::Axis(w))) => {
            desc.angular_velocity = w
                .iter()
                .enumerate()
                .map(|(k, &c)| value(Some(c), 0.0, &format!("{at}.angular_velocity[{k}]")))
                .collect::<Result<_, _>>()?;
        }
        (n, Some(_)) => {
            return Err(SceneError::at(
                format!("{at}.angular_velocity"),
                if n == 2 {
                    "a 2D angular velocity is one number (radians/s)"
                } else {
                    "a 3D angular velocity is [x, y, z] (radians/s about each axis)"
                },
            ));
        }
    }
    if spec.mass.is_some() && spec.density.is_some() {
        return Err(SceneError::at(
            format!("{at}.mass"),
            "give `mass` or `density`, not both",
        ));
    }
    if let Some(m) = spec.mass {
        desc.mass = Some(value(Some(m), 1.0, &format!("{at}.mass"))?);
        desc.density = None;
    }
    if let Some(d) = spec.density {
        desc.density = Some(value(Some(d), 1.0, &format!("{at}.density"))?);
    }
    desc.friction = value(spec.friction, 0.5, &format!("{at}.friction"))?;
    desc.restitution = value(spec.restitution, 0.0, &format!("{at}.restitution"))?;
    Ok(desc)
}

/// One attachment's description.
fn attachment<D: Dim>(
    spec: &AttachmentSpec,
    at: &str,
    bodies: usize,
    rigid: usize,
) -> Result<AttachmentDesc<D>, SceneError> {
    if spec.body >= bodies {
        return Err(SceneError::at(
            format!("{at}.body"),
            format!("there is no body {} (the scene has {bodies})", spec.body),
        ));
    }
    if let Some(j) = spec.rigid_body
        && j >= rigid
    {
        return Err(SceneError::at(
            format!("{at}.rigid_body"),
            format!("there is no rigid body {j} (the scene has {rigid})"),
        ));
    }
    let radius = value(Some(spec.radius), 0.0, &format!("{at}.radius"))?;
    if radius <= 0.0 {
        return Err(SceneError::at(
            format!("{at}.radius"),
            format!("{radius} is not positive"),
        ));
    }
    let stiffness = value(spec.stiffness, 1.0, &format!("{at}.stiffness"))?;
    if !(stiffness > 0.0 && stiffness <= 1.0) {
        return Err(SceneError::at(
            format!("{at}.stiffness"),
            format!("{stiffness} is not in (0, 1]"),
        ));
    }
    Ok(AttachmentDesc {
        body: spec.body,
        at: to_point::<D>(&spec.at, &format!("{at}.at"))?,
        radius,
        rigid_body: spec.rigid_body,
        stiffness,
    })
}

/// The scene's rigid bodies and attachments, checked field by field.
pub(crate) fn rigid_of<D: Dim>(spec: &SceneSpec) -> Result<SceneRigid<D>, SceneError> {
    if spec.rigid_bodies.len() > MAX_RIGID_BODIES {
        return Err(SceneError::at(
            "rigid_bodies",
            format!(
                "{} rigid bodies, over the limit of {MAX_RIGID_BODIES}",
                spec.rigid_bodies.len()
            ),
        ));
    }
    let bodies = spec
        .rigid_bodies
        .iter()
        .enumerate()
        .map(|(i, b)| body::<D>(b, &format!("rigid_bodies[{i}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let attachments = spec
        .attachments
        .iter()
        .enumerate()
        .map(|(i, a)| {
            attachment::<D>(
                a,
                &format!("attachments[{i}]"),
                spec.bodies.len(),
                bodies.len(),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SceneRigid {
        bodies,
        attachments,
    })
}

/// A rigid body's state in a result.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub(crate) fn rigid_result(state: RigidState, dims: usize) -> crate::result::RigidBodyResult {
    let (angle, rotation) = if dims == 2 {
        (state.rotation.first().copied(), None)
    } else {
        let q = &state.rotation;
        (None, (q.len() == 4).then(|| [q[0], q[1], q[2], q[3]]))
    };
    crate::result::RigidBodyResult {
        position: state.position,
        angle,
        rotation,
        velocity: state.velocity,
        angular_velocity: state.angular_velocity,
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl<D: SceneDim> crate::SceneOf<D> {
    /// A Rapier world of the scene's rigid bodies and attachments, coupled to its soft world
    /// (`world`) with the walls and obstacles mirrored for the rigid bodies; step both with
    /// [`CouplingOf::step`](softbody_rapier::CouplingOf::step).
    ///
    /// # Errors
    /// A [`SceneError`] at the rigid body or attachment that cannot be made.
    pub fn coupling(&self) -> Result<D::Coupling, SceneError> {
        use softbody_rapier::CouplingOf;
        let mut c = D::Coupling::default();
        for (i, b) in self.rigid.bodies.iter().enumerate() {
            c.add_rigid(b)
                .map_err(|e| SceneError::at(format!("rigid_bodies[{i}]"), e.to_string()))?;
        }
        c.mirror(&self.world, true);
        for (i, a) in self.rigid.attachments.iter().enumerate() {
            let key = self.keys.get(a.body).copied().unwrap_or(0);
            let body = self.world.pieces_of(key).next().unwrap_or(a.body);
            c.attach_to(&self.world, body, a.at, a.radius, a.rigid_body, a.stiffness)
                .map_err(|e| SceneError::at(format!("attachments[{i}]"), e.to_string()))?;
        }
        Ok(c)
    }
}
