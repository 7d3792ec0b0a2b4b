//! The physical parts of a scene: the world's settings, obstacles, and each body's collision,
//! plasticity and region settings.

use softbody::Dim;
use softbody::fracture::{Cut, Fracture};
use softbody::params::{
    COLLISION_ITERATIONS, COLLISION_RADIUS, FRACTURE_MAX_BREAKS, FRACTURE_MIN_PIECE,
    FRACTURE_ROTATION, FRACTURE_STRAIN, FRICTION, GRAVITY, PLASTIC_CREEP, PLASTIC_MAX,
    PLASTIC_YIELD, REGION_WIDTH, RESTITUTION, SUBSTEPS,
};
use softbody::world::{Bounds, Keyframe, Motion, Obstacle, Shape, WorldSettings};
use softbody::{Body, Error, Plasticity};

use crate::convert::{core, shortest, to_point};
use crate::error::SceneError;
use crate::spec::{
    BodySpec, Coords, CutSpec, FractureSpec, MotionSpec, ObstacleSpec, SceneSpec, ShapeSpec,
};

/// True when the scene asks for anything that only the continuous mode does.
pub(crate) fn physical_field(spec: &SceneSpec) -> Option<String> {
    let scene = [
        ("gravity", spec.gravity.is_some()),
        ("bounds", spec.bounds.is_some()),
        ("obstacles", !spec.obstacles.is_empty()),
        (
            "particle_collisions",
            spec.particle_collisions == Some(true),
        ),
        ("rigid_bodies", !spec.rigid_bodies.is_empty()),
        ("attachments", !spec.attachments.is_empty()),
    ];
    if let Some((field, _)) = scene.iter().find(|(_, on)| *on) {
        return Some((*field).to_string());
    }
    spec.bodies.iter().enumerate().find_map(|(i, b)| {
        if b.plasticity.is_some() {
            Some(format!("bodies[{i}].plasticity"))
        } else if b.regions.is_some() {
            Some(format!("bodies[{i}].regions"))
        } else {
            None
        }
    })
}

/// The world's settings from the scene.
pub(crate) fn world_settings<D: Dim>(spec: &SceneSpec) -> Result<WorldSettings<D>, SceneError> {
    let mut s = WorldSettings::<D>::default();
    if let Some(g) = &spec.gravity {
        let v = to_point::<D>(g, "gravity")?;
        for k in 0..D::N {
            GRAVITY
                .check(f64::from(D::component(v, k)))
                .map_err(|e| core(format!("gravity[{k}]"), e))?;
        }
        s.gravity = v;
    }
    if let Some(b) = &spec.bounds {
        let min = to_point::<D>(&b.min, "bounds.min")?;
        let max = to_point::<D>(&b.max, "bounds.max")?;
        s.bounds = Some(Bounds::new(min, max).map_err(|e| located(e, "bounds"))?);
    }
    if let Some(r) = spec.restitution {
        s.restitution = RESTITUTION.check(r).map_err(|e| core("restitution", e))?;
    }
    if let Some(f) = spec.friction {
        s.friction = FRICTION.check(f).map_err(|e| core("friction", e))?;
    }
    if let Some(n) = spec.substeps {
        s.substeps = SUBSTEPS.check(n as f64).map_err(|e| core("substeps", e))? as u32;
    }
    if let Some(n) = spec.collision_iterations {
        s.collision_iterations = COLLISION_ITERATIONS
            .check(n as f64)
            .map_err(|e| core("collision_iterations", e))? as u32;
    }
    s.particle_collisions = spec.particle_collisions.unwrap_or(false);
    Ok(s)
}

/// An error from the core whose `what` is a field under `at` (`shape.radius` → `at.shape.radius`).
fn located(e: Error, at: &str) -> SceneError {
    match &e {
        Error::InvalidValue {
            what,
            index,
            message,
        } => {
            let field = what.rsplit('.').next().unwrap_or(what);
            let list = what.ends_with("vertices")
                || what.ends_with("keys")
                || what.ends_with("half_extents")
                || what.ends_with("min")
                || what.ends_with("max");
            let place = if list {
                format!("{at}.{field}[{index}]")
            } else {
                format!("{at}.{field}")
            };
            SceneError::at(place, message.clone())
        }
        _ => core(at, e),
    }
}

/// A required finite number (ranges are the core's to check).
pub(crate) fn number(v: Option<f64>, at: &str, what: &str) -> Result<f32, SceneError> {
    let v = v.ok_or_else(|| SceneError::at(at, format!("a {what} needs this field")))?;
    if v.is_finite() {
        Ok(v as f32)
    } else {
        Err(SceneError::at(at, format!("{v} is not a finite number")))
    }
}

/// An error naming the first field that is `given` but not `allowed` for `what` ("a circle").
pub(crate) fn only_fields(
    what: &str,
    at: &str,
    allowed: &[&str],
    given: &[(&str, bool)],
) -> Result<(), SceneError> {
    match given
        .iter()
        .find(|(field, is)| *is && !allowed.contains(field))
    {
        Some((field, _)) => Err(SceneError::at(
            format!("{at}.{field}"),
            format!("{what} has no `{field}`"),
        )),
        None => Ok(()),
    }
}

fn shape<D: Dim>(spec: &ShapeSpec, at: &str) -> Result<Shape<D>, SceneError> {
    let allowed: &[&str] = match spec.kind.as_str() {
        "circle" => &["radius"],
        "box" => &["half_extents"],
        "capsule" => &["half_length", "radius"],
        "polygon" => &["vertices"],
        other => {
            return Err(SceneError::at(
                format!("{at}.type"),
                format!("unknown shape {other:?} (known: circle, box, capsule, polygon)"),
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
        ],
    )?;
    let s = match spec.kind.as_str() {
        "circle" => Shape::ball(number(spec.radius, &format!("{at}.radius"), "circle")?),
        "box" => {
            let h = spec.half_extents.ok_or_else(|| {
                SceneError::at(format!("{at}.half_extents"), "a box needs this field")
            })?;
            Shape::cuboid(to_point::<D>(&h, &format!("{at}.half_extents"))?)
        }
        "capsule" => Shape::capsule(
            number(spec.half_length, &format!("{at}.half_length"), "capsule")?,
            number(spec.radius, &format!("{at}.radius"), "capsule")?,
        ),
        _ => {
            let v = spec.vertices.as_ref().ok_or_else(|| {
                SceneError::at(format!("{at}.vertices"), "a polygon needs this field")
            })?;
            let mut points = Vec::with_capacity(v.len());
            for (i, p) in v.iter().enumerate() {
                points.push(to_point::<D>(p, &format!("{at}.vertices[{i}]"))?);
            }
            Shape::convex_polygon(points)
        }
    };
    s.map_err(|e| located(e, at))
}

fn motion<D: Dim>(spec: &MotionSpec, at: &str) -> Result<Motion<D>, SceneError> {
    let allowed: &[&str] = match spec.kind.as_str() {
        "line" => &["to", "period"],
        "circle" => &["centre", "period"],
        "keyframes" => &["keys", "repeat"],
        other => {
            return Err(SceneError::at(
                format!("{at}.type"),
                format!("unknown motion {other:?} (known: line, circle, keyframes)"),
            ));
        }
    };
    only_fields(
        &format!("a {} motion", spec.kind),
        at,
        allowed,
        &[
            ("to", spec.to.is_some()),
            ("centre", spec.centre.is_some()),
            ("period", spec.period.is_some()),
            ("keys", spec.keys.is_some()),
            ("repeat", spec.repeat.is_some()),
        ],
    )?;
    let need = |v: Option<Coords>, field: &str| {
        v.ok_or_else(|| SceneError::at(format!("{at}.{field}"), "this motion needs this field"))
            .and_then(|p| to_point::<D>(&p, &format!("{at}.{field}")))
    };
    let period = || number(spec.period, &format!("{at}.period"), "motion");
    let m = match spec.kind.as_str() {
        "line" => Motion::Line {
            to: need(spec.to, "to")?,
            period: period()?,
        },
        "circle" => Motion::Circle {
            centre: need(spec.centre, "centre")?,
            period: period()?,
        },
        _ => {
            let keys = spec
                .keys
                .as_ref()
                .ok_or_else(|| SceneError::at(format!("{at}.keys"), "keyframes need `keys`"))?;
            let mut out = Vec::with_capacity(keys.len());
            for (i, k) in keys.iter().enumerate() {
                let here = format!("{at}.keys[{i}]");
                out.push(Keyframe {
                    time: number(Some(k.time), &format!("{here}.time"), "key")?,
                    position: to_point::<D>(&k.position, &format!("{here}.position"))?,
                    angle: number(
                        Some(k.angle.unwrap_or(0.0)),
                        &format!("{here}.angle"),
                        "key",
                    )?,
                });
            }
            Motion::Keyframes {
                keys: out,
                repeat: spec.repeat.unwrap_or(false),
            }
        }
    };
    m.validate().map_err(|e| located(e, at))?;
    Ok(m)
}

/// One obstacle from the scene.
pub(crate) fn obstacle<D: Dim>(spec: &ObstacleSpec, at: &str) -> Result<Obstacle<D>, SceneError> {
    let shape = shape::<D>(&spec.shape, &format!("{at}.shape"))?;
    let position = match &spec.position {
        Some(p) => to_point::<D>(p, &format!("{at}.position"))?,
        None => D::zero(),
    };
    let mut o = Obstacle::new(shape, position).map_err(|e| located(e, at))?;
    if let Some(a) = spec.angle {
        o = o
            .with_angle(number(Some(a), &format!("{at}.angle"), "obstacle")?)
            .map_err(|e| located(e, at))?;
    }
    if let Some(m) = &spec.motion {
        let m = motion::<D>(m, &format!("{at}.motion"))?;
        o = o.with_motion(m).map_err(|e| located(e, at))?;
    }
    Ok(o.with_cuts(spec.cuts.unwrap_or(false)))
}

/// A body's fracture limits from the scene.
pub(crate) fn fracture(spec: &FractureSpec, at: &str) -> Result<Fracture, SceneError> {
    let here = format!("{at}.fracture");
    let strain = FRACTURE_STRAIN
        .check(spec.strain.unwrap_or(FRACTURE_STRAIN.default))
        .map_err(|e| core(format!("{here}.strain"), e))?;
    let rotation = FRACTURE_ROTATION
        .check(spec.rotation.unwrap_or(FRACTURE_ROTATION.default))
        .map_err(|e| core(format!("{here}.rotation"), e))?;
    let count = |v: Option<f64>, p: &softbody::ParamSpec, field: &str| {
        let v = v.unwrap_or(p.default);
        p.check(v).map_err(|e| core(format!("{here}.{field}"), e))?;
        if v.fract() != 0.0 {
            return Err(SceneError::at(
                format!("{here}.{field}"),
                format!("{v} is not a whole number"),
            ));
        }
        Ok(v as u32)
    };
    let max_breaks = count(
        spec.max_breaks_per_step,
        &FRACTURE_MAX_BREAKS,
        "max_breaks_per_step",
    )?;
    let min_piece = count(spec.min_piece, &FRACTURE_MIN_PIECE, "min_piece")?;
    Fracture::new(strain, rotation, max_breaks, min_piece).map_err(|e| core(&here, e))
}

/// A cut from the scene: a segment in 2D, a blade in 3D.
pub(crate) fn cut<D: Dim>(spec: &CutSpec, at: &str) -> Result<Cut<D>, SceneError> {
    let given = [
        ("from", spec.from.is_some()),
        ("to", spec.to.is_some()),
        ("point", spec.point.is_some()),
        ("normal", spec.normal.is_some()),
        ("half_size", spec.half_size.is_some()),
    ];
    fn need<'a>(
        c: &'a Option<Coords>,
        at: &str,
        field: &str,
        what: &str,
    ) -> Result<&'a Coords, SceneError> {
        c.as_ref().ok_or_else(|| {
            SceneError::at(format!("{at}.{field}"), format!("{what} needs `{field}`"))
        })
    }
    if D::N == 2 {
        only_fields("a 2D cut (a segment)", at, &["from", "to"], &given)?;
        let from = to_point::<D>(
            need(&spec.from, at, "from", "a 2D cut")?,
            &format!("{at}.from"),
        )?;
        let to = to_point::<D>(need(&spec.to, at, "to", "a 2D cut")?, &format!("{at}.to"))?;
        Cut::segment(from, to).map_err(|e| match e {
            Error::InvalidValue { message, .. } => SceneError::at(at, message),
            other => core(at, other),
        })
    } else {
        only_fields(
            "a 3D cut (a blade)",
            at,
            &["point", "normal", "half_size"],
            &given,
        )?;
        let point = to_point::<D>(
            need(&spec.point, at, "point", "a blade")?,
            &format!("{at}.point"),
        )?;
        let normal = to_point::<D>(
            need(&spec.normal, at, "normal", "a blade")?,
            &format!("{at}.normal"),
        )?;
        let half = spec.half_size.ok_or_else(|| {
            SceneError::at(
                format!("{at}.half_size"),
                "a blade needs `half_size`: [u, v]",
            )
        })?;
        let half32 = [half[0] as f32, half[1] as f32];
        if !half32.iter().all(|h| h.is_finite() && *h > 0.0) || half.iter().any(|h| *h > 1e9) {
            return Err(SceneError::at(
                format!("{at}.half_size"),
                format!("{half:?}: half-extents must be positive and at most 1e9"),
            ));
        }
        Cut::blade(point, normal, half32).map_err(|e| match e {
            Error::InvalidValue { what, message, .. } => {
                let field = what.rsplit('.').next().unwrap_or("");
                SceneError::at(
                    if field == "cut" {
                        at.to_string()
                    } else {
                        format!("{at}.{field}")
                    },
                    message,
                )
            }
            other => core(at, other),
        })
    }
}

/// A body's collision, plasticity and region settings, and its initial velocity.
/// The body's physical values checked from the file alone, before the body is built (so that a
/// bad value costs no build): the same checks [`body_physics`] applies.
pub(crate) fn check_body_physics<D: Dim>(spec: &BodySpec, at: &str) -> Result<(), SceneError> {
    if let Some(r) = spec.collision_radius {
        COLLISION_RADIUS
            .check(r)
            .map_err(|e| core(format!("{at}.collision_radius"), e))?;
    }
    if let Some(p) = &spec.plasticity {
        let here = format!("{at}.plasticity");
        for (field, spec, value) in [
            ("yield", &PLASTIC_YIELD, p.yield_strain),
            ("creep", &PLASTIC_CREEP, p.creep),
            ("max", &PLASTIC_MAX, p.max),
        ] {
            spec.check(value.unwrap_or(spec.default))
                .map_err(|e| core(format!("{here}.{field}"), e))?;
        }
    }
    if let Some(r) = &spec.regions {
        REGION_WIDTH
            .check(r.width as f64)
            .map_err(|e| core(format!("{at}.regions.width"), e))?;
    }
    if let Some(v) = &spec.velocity {
        to_point::<D>(v, &format!("{at}.velocity"))?;
    }
    if let Some(f) = &spec.fracture {
        fracture(f, at)?;
    }
    for (k, c) in spec.cuts.iter().enumerate() {
        cut::<D>(c, &format!("{at}.cuts[{k}]"))?;
    }
    Ok(())
}

pub(crate) fn body_physics<D: Dim>(
    body: &mut Body<D>,
    spec: &BodySpec,
    at: &str,
) -> Result<(), SceneError> {
    if let Some(r) = spec.collision_radius {
        let r = COLLISION_RADIUS
            .check(r)
            .map_err(|e| core(format!("{at}.collision_radius"), e))?;
        body.set_collision_radius(r * body.spacing())
            .map_err(|e| core(format!("{at}.collision_radius"), e))?;
    }
    body.set_self_collision(spec.self_collision.unwrap_or(false));
    if let Some(p) = &spec.plasticity {
        let here = format!("{at}.plasticity");
        let yield_strain = PLASTIC_YIELD
            .check(p.yield_strain.unwrap_or(PLASTIC_YIELD.default))
            .map_err(|e| core(format!("{here}.yield"), e))?;
        let creep = PLASTIC_CREEP
            .check(p.creep.unwrap_or(PLASTIC_CREEP.default))
            .map_err(|e| core(format!("{here}.creep"), e))?;
        let max = PLASTIC_MAX
            .check(p.max.unwrap_or(PLASTIC_MAX.default))
            .map_err(|e| core(format!("{here}.max"), e))?;
        let plasticity = Plasticity::new(yield_strain, creep, max).map_err(|e| core(&here, e))?;
        body.set_plasticity(Some(plasticity))
            .map_err(|e| core(&here, e))?;
    }
    if let Some(r) = &spec.regions {
        let here = format!("{at}.regions.width");
        REGION_WIDTH
            .check(r.width as f64)
            .map_err(|e| core(&here, e))?;
        body.set_regions(Some(r.width as usize))
            .map_err(|e| core(&here, e))?;
    }
    if let Some(v) = &spec.velocity {
        let v = to_point::<D>(v, &format!("{at}.velocity"))?;
        body.set_velocities(&vec![v; body.len()])
            .map_err(|e| core(format!("{at}.velocity"), e))?;
    }
    if let Some(f) = &spec.fracture {
        body.set_fracture(Some(fracture(f, at)?))
            .map_err(|e| core(format!("{at}.fracture"), e))?;
    }
    Ok(())
}

/// The scene-file form of an obstacle: its shape, its starting place and its motion (a moved
/// static obstacle is saved where it is now).
pub fn obstacle_spec<D: Dim>(o: &Obstacle<D>) -> ObstacleSpec {
    let p2 = coords::<D>;
    let shape = match o.shape() {
        Shape::Ball { radius } => ShapeSpec {
            kind: "circle".into(),
            radius: Some(shortest(*radius)),
            ..ShapeSpec::default()
        },
        Shape::Cuboid { half } => ShapeSpec {
            kind: "box".into(),
            half_extents: Some(p2(*half)),
            ..ShapeSpec::default()
        },
        Shape::Capsule {
            half_length,
            radius,
        } => ShapeSpec {
            kind: "capsule".into(),
            half_length: Some(shortest(*half_length)),
            radius: Some(shortest(*radius)),
            ..ShapeSpec::default()
        },
        Shape::Convex { vertices, .. } => ShapeSpec {
            kind: "polygon".into(),
            vertices: Some(vertices.iter().map(|&v| p2(v)).collect()),
            ..ShapeSpec::default()
        },
    };
    let (position, angle) = if o.is_scripted() {
        o.start()
    } else {
        (o.position(), o.angle())
    };
    let motion = match o.motion() {
        Motion::Static => None,
        Motion::Line { to, period } => Some(MotionSpec {
            kind: "line".into(),
            to: Some(p2(*to)),
            period: Some(shortest(*period)),
            ..MotionSpec::default()
        }),
        Motion::Circle { centre, period } => Some(MotionSpec {
            kind: "circle".into(),
            centre: Some(p2(*centre)),
            period: Some(shortest(*period)),
            ..MotionSpec::default()
        }),
        Motion::Keyframes { keys, repeat } => Some(MotionSpec {
            kind: "keyframes".into(),
            keys: Some(
                keys.iter()
                    .map(|k| crate::spec::KeySpec {
                        time: shortest(k.time),
                        position: p2(k.position),
                        angle: Some(shortest(k.angle)),
                    })
                    .collect(),
            ),
            repeat: Some(*repeat),
            ..MotionSpec::default()
        }),
    };
    ObstacleSpec {
        shape,
        position: Some(p2(position)),
        angle: (angle != 0.0).then_some(shortest(angle)),
        motion,
        cuts: o.cuts().then_some(true),
    }
}

/// Writes a world's physical settings and obstacles into a scene spec.
pub fn put_world<D: Dim>(spec: &mut SceneSpec, world: &softbody::World<D>) {
    let s = world.settings();
    let d = WorldSettings::<D>::default();
    let p2 = coords::<D>;
    spec.gravity = (s.gravity != D::zero()).then_some(p2(s.gravity));
    spec.bounds = s.bounds.map(|b| crate::spec::BoundsSpec {
        min: p2(b.min),
        max: p2(b.max),
    });
    spec.obstacles = world.obstacles().iter().map(obstacle_spec::<D>).collect();
    spec.particle_collisions = s.particle_collisions.then_some(true);
    spec.restitution = (s.restitution != d.restitution).then_some(shortest(s.restitution));
    spec.friction = (s.friction != d.friction).then_some(shortest(s.friction));
    spec.substeps = (s.substeps != d.substeps).then_some(u64::from(s.substeps));
    spec.collision_iterations = (s.collision_iterations != d.collision_iterations)
        .then_some(u64::from(s.collision_iterations));
}

/// A vector as the scene file writes it: `[x, y]` or `[x, y, z]`.
pub fn coords<D: Dim>(v: D::Vector) -> Coords {
    let c = |k: usize| shortest(D::component(v, k));
    if D::N == 2 {
        Coords::Two([c(0), c(1)])
    } else {
        Coords::Three([c(0), c(1), c(2)])
    }
}
