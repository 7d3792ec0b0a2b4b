//! Rigid bodies from descriptions ([`RigidBodyDesc`]), their states and outlines, and
//! [`CouplingOf`] for this dimension's [`Coupling`].

use super::rapier::prelude::{ColliderBuilder, RigidBodyBuilder, RigidBodyHandle};
use super::{
    Anchor, Coupling, D, DIM, angvel_of, angvel_out, from_rapier, heightfield_of, outline_of,
    pose_from, rotation_out, spin_speed, to_rapier, vector_of,
};
use crate::{
    CouplingError, CouplingOf, CouplingStats, MAX_SHAPE_POINTS, RigidBodyDesc, RigidKind,
    RigidOutline, RigidShape, RigidState,
};
use softbody::{Dim, Error, World};

/// The largest length a shape may have, world units.
const MAX_LENGTH: f32 = 1.0e7;

/// `v` if positive, finite and at most [`MAX_LENGTH`].
fn length(v: f32, what: &str) -> Result<f32, CouplingError> {
    if v > 0.0 && v <= MAX_LENGTH {
        Ok(v)
    } else {
        Err(CouplingError::invalid(
            what,
            v,
            "positive, finite and at most 1e7",
        ))
    }
}

/// `v` if positive and finite.
fn positive(v: f32, what: &str) -> Result<f32, CouplingError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(CouplingError::invalid(what, v, "positive and finite"))
    }
}

/// Points from lists of numbers, at least `min` and at most [`MAX_SHAPE_POINTS`].
fn points(
    ps: &[Vec<f32>],
    min: usize,
    what: &str,
) -> Result<Vec<super::rapier::math::Vector>, CouplingError> {
    if ps.len() < min || ps.len() > MAX_SHAPE_POINTS {
        return Err(CouplingError::invalid(
            what,
            format!("{} points", ps.len()),
            &format!("at least {min} and at most {MAX_SHAPE_POINTS} points"),
        ));
    }
    ps.iter()
        .enumerate()
        .map(|(i, p)| vector_of(p, &format!("{what}[{i}]")))
        .collect()
}

/// The collider of a shape.
fn collider(shape: &RigidShape) -> Result<ColliderBuilder, CouplingError> {
    Ok(match shape {
        RigidShape::Ball { radius } => ColliderBuilder::ball(length(*radius, "a ball's radius")?),
        RigidShape::Cuboid { half } => {
            let h = vector_of(half, "a cuboid's half-extents")?;
            for k in 0..DIM {
                length(h[k], "a cuboid's half-extent")?;
            }
            super::cuboid(h)
        }
        RigidShape::Capsule {
            half_length,
            radius,
        } => {
            if !(*half_length >= 0.0 && *half_length <= MAX_LENGTH) {
                return Err(CouplingError::invalid(
                    "a capsule's half_length",
                    half_length,
                    "at least 0 and at most 1e7",
                ));
            }
            ColliderBuilder::capsule_x(*half_length, length(*radius, "a capsule's radius")?)
        }
        RigidShape::Convex { points: ps } => {
            let ps = points(ps, DIM + 1, "a convex shape's points")?;
            ColliderBuilder::convex_hull(&ps).ok_or_else(|| {
                CouplingError::invalid(
                    "a convex shape's points",
                    "degenerate",
                    "not all on one line (or plane in 3D)",
                )
            })?
        }
        RigidShape::Trimesh {
            vertices,
            triangles,
        } => {
            let vs = points(vertices, 3, "a mesh's vertices")?;
            if triangles.is_empty() || triangles.len() > MAX_SHAPE_POINTS {
                return Err(CouplingError::invalid(
                    "a mesh's triangles",
                    format!("{} triangles", triangles.len()),
                    &format!("at least 1 and at most {MAX_SHAPE_POINTS}"),
                ));
            }
            if let Some((i, t)) = triangles
                .iter()
                .enumerate()
                .find(|(_, t)| t.iter().any(|&v| v as usize >= vs.len()))
            {
                return Err(CouplingError::invalid(
                    format!("a mesh's triangle {i}"),
                    format!("{t:?}"),
                    &format!("indices below the {} vertices", vs.len()),
                ));
            }
            ColliderBuilder::trimesh(vs, triangles.clone()).map_err(|e| {
                CouplingError::invalid("a mesh", format!("{e:?}"), "a valid triangle mesh")
            })?
        }
        RigidShape::Heightfield { heights, scale } => {
            let count: usize = heights.iter().map(Vec::len).sum();
            if count > MAX_SHAPE_POINTS {
                return Err(CouplingError::invalid(
                    "a heightfield's heights",
                    format!("{count} heights"),
                    &format!("at most {MAX_SHAPE_POINTS}"),
                ));
            }
            if let Some(h) = heights.iter().flatten().find(|h| !h.is_finite()) {
                return Err(CouplingError::invalid("a height", h, "finite"));
            }
            let s = vector_of(scale, "a heightfield's scale")?;
            for k in 0..DIM {
                length(s[k], "a heightfield's scale")?;
            }
            heightfield_of(heights, s)?
        }
    })
}

impl Coupling {
    /// Adds a rigid body of one collider from its description; returns its handle.
    ///
    /// # Errors
    /// [`CouplingError::Invalid`] naming the value at fault; nothing is added then.
    pub fn add_rigid_body(
        &mut self,
        desc: &RigidBodyDesc,
    ) -> Result<RigidBodyHandle, CouplingError> {
        let position = vector_of(&desc.position, "the position")?;
        let pose = pose_from(position, &desc.rotation)?;
        let velocity = vector_of(&desc.velocity, "the velocity")?;
        let spin = angvel_of(&desc.angular_velocity)?;
        let mut co = collider(&desc.shape)?;
        if !(desc.friction >= 0.0 && desc.friction.is_finite()) {
            return Err(CouplingError::invalid(
                "the friction",
                desc.friction,
                "at least 0, finite",
            ));
        }
        if !(0.0..=1.0).contains(&desc.restitution) {
            return Err(CouplingError::invalid(
                "the restitution",
                desc.restitution,
                "in [0, 1]",
            ));
        }
        co = co.friction(desc.friction).restitution(desc.restitution);
        co = match (desc.mass, desc.density) {
            (Some(m), _) => co.mass(positive(m, "the mass")?),
            (None, Some(d)) => co.density(positive(d, "the density")?),
            (None, None) => co,
        };
        let builder = match desc.kind {
            RigidKind::Dynamic => RigidBodyBuilder::dynamic(),
            RigidKind::Fixed => RigidBodyBuilder::fixed(),
            RigidKind::Kinematic => RigidBodyBuilder::kinematic_velocity_based(),
        };
        // The soft world's substeps keep every collider's travel per substep within a collision
        // radius, its turn included (`Stage::sweep`), so Rapier's per-substep cap on turning is
        // not needed, and a spin a scene gives is kept.
        let builder = builder.pose(pose).allow_fast_rotation(true);
        let builder = if desc.kind == RigidKind::Fixed {
            builder
        } else {
            builder.linvel(velocity).angvel(spin)
        };
        let rapier = self.rapier_mut();
        let handle = rapier.bodies.insert(builder);
        rapier
            .colliders
            .insert_with_parent(co, handle, &mut rapier.bodies);
        self.described.push(handle);
        Ok(handle)
    }

    /// Sets the density (mass per unit area in 2D, volume in 3D) of rigid body `handle`'s
    /// colliders and their friction; `None` keeps one as it is.
    ///
    /// # Errors
    /// [`CouplingError::NoRigidBody`] for a handle that is gone; [`CouplingError::Invalid`] for a
    /// density that is not positive and finite or a friction that is negative or not finite.
    /// Nothing is changed then.
    pub fn set_material(
        &mut self,
        handle: RigidBodyHandle,
        density: Option<f32>,
        friction: Option<f32>,
    ) -> Result<(), CouplingError> {
        if let Some(d) = density {
            positive(d, "the density")?;
        }
        if let Some(f) = friction
            && !(f >= 0.0 && f.is_finite())
        {
            return Err(CouplingError::invalid(
                "the friction",
                f,
                "at least 0, finite",
            ));
        }
        let rapier = self.rapier_mut();
        let rb = rapier.bodies.get(handle).ok_or_else(|| {
            let (i, g) = handle.into_raw_parts();
            CouplingError::NoRigidBody(i, g)
        })?;
        for c in rb.colliders().to_vec() {
            if let Some(co) = rapier.colliders.get_mut(c) {
                if let Some(d) = density {
                    co.set_density(d);
                }
                if let Some(f) = friction {
                    co.set_friction(f);
                }
            }
        }
        if let Some(rb) = rapier.bodies.get_mut(handle) {
            rb.wake_up(true);
        }
        Ok(())
    }

    /// Removes rigid body `handle` with its colliders, joints and the attachments to it (and lets
    /// go of it if held). Returns whether it was there.
    pub fn remove_rigid_body(&mut self, handle: RigidBodyHandle) -> bool {
        if self.rapier_mut().remove_body(handle).is_none() {
            return false;
        }
        self.described.retain(|&h| h != handle);
        self.attachments_retain(|a| a.anchor != Anchor::Rigid(handle));
        if self.held.is_some_and(|h| h.body == handle) {
            self.held = None;
        }
        self.refresh();
        true
    }

    /// The rigid bodies added from descriptions, in that order.
    pub fn described(&self) -> &[RigidBodyHandle] {
        &self.described
    }

    /// A rigid body's state as numbers (`None` for a handle that is gone).
    pub fn rigid_state_of(&self, handle: RigidBodyHandle) -> Option<RigidState> {
        let rb = self.rapier().bodies.get(handle)?;
        Some(RigidState {
            position: rb.translation().to_array().to_vec(),
            rotation: rotation_out(rb.position()),
            velocity: rb.linvel().to_array().to_vec(),
            angular_velocity: angvel_out(rb.angvel()),
            mass: if rb.is_dynamic() { rb.mass() } else { 0.0 },
            friction: rb
                .colliders()
                .first()
                .and_then(|&c| self.rapier().colliders.get(c))
                .map_or(0.0, |co| co.friction()),
        })
    }
}

impl CouplingOf<D> for Coupling {
    fn step(&mut self, soft: &mut World<D>) -> Result<(), Error> {
        Coupling::step(self, soft)
    }

    fn add_rigid(&mut self, desc: &RigidBodyDesc) -> Result<usize, CouplingError> {
        self.add_rigid_body(desc)?;
        Ok(self.described.len() - 1)
    }

    fn rigid_count(&self) -> usize {
        self.described.len()
    }

    fn rigid_state(&self, index: usize) -> Option<RigidState> {
        self.rigid_state_of(*self.described.get(index)?)
    }

    fn attach_to(
        &mut self,
        soft: &World<D>,
        body: usize,
        at: <D as Dim>::Vector,
        radius: f32,
        rigid: Option<usize>,
        stiffness: f32,
    ) -> Result<usize, CouplingError> {
        let anchor = match rigid {
            None => Anchor::Fixed,
            Some(j) => Anchor::Rigid(
                *self
                    .described
                    .get(j)
                    .ok_or(CouplingError::NoRigidBody(j as u32, 0))?,
            ),
        };
        self.attach(soft, body, at, radius, anchor, stiffness)
    }

    fn mirror(&mut self, soft: &World<D>, on: bool) {
        self.mirror_surfaces(soft, on);
    }

    fn outlines(&self) -> Vec<RigidOutline> {
        let rapier = self.rapier();
        let mut out = Vec::new();
        for (handle, rb) in rapier.bodies.iter() {
            let lines: Vec<_> = rb
                .colliders()
                .iter()
                .filter_map(|&c| rapier.colliders.get(c))
                .filter(|co| co.user_data != super::contacts::MIRROR)
                .flat_map(outline_of)
                .collect();
            if lines.is_empty() {
                continue;
            }
            let kind = if rb.is_dynamic() {
                RigidKind::Dynamic
            } else if rb.is_fixed() {
                RigidKind::Fixed
            } else {
                RigidKind::Kinematic
            };
            out.push(RigidOutline {
                index: self.described.iter().position(|&h| h == handle),
                kind,
                lines,
            });
        }
        for (_, co) in rapier.colliders.iter() {
            if co.parent().is_none() && co.user_data != super::contacts::MIRROR {
                out.push(RigidOutline {
                    index: None,
                    kind: RigidKind::Fixed,
                    lines: outline_of(co),
                });
            }
        }
        out
    }

    fn coupling_stats(&self) -> CouplingStats {
        self.stats()
    }

    fn rigid_kind(&self, index: usize) -> Option<RigidKind> {
        let rb = self.rapier().bodies.get(*self.described.get(index)?)?;
        Some(if rb.is_dynamic() {
            RigidKind::Dynamic
        } else if rb.is_fixed() {
            RigidKind::Fixed
        } else {
            RigidKind::Kinematic
        })
    }

    fn pick_rigid(
        &self,
        origin: <D as Dim>::Vector,
        dir: <D as Dim>::Vector,
        radius: f32,
    ) -> Option<(usize, <D as Dim>::Vector)> {
        let (handle, at) = self.pick(to_rapier(origin), to_rapier(dir), radius)?;
        let index = self.described.iter().position(|&h| h == handle)?;
        Some((index, from_rapier(at)))
    }

    fn hold_rigid(&mut self, index: usize, at: <D as Dim>::Vector) -> Result<(), CouplingError> {
        let handle = *self
            .described
            .get(index)
            .ok_or(CouplingError::NoRigidBody(index as u32, 0))?;
        self.hold(handle, to_rapier(at))
    }

    fn drag_rigid(&mut self, target: <D as Dim>::Vector) {
        self.drag_hold(to_rapier(target));
    }

    fn let_go_rigid(&mut self) {
        self.let_go();
    }

    fn held_rigid(&self) -> Option<(usize, <D as Dim>::Vector, <D as Dim>::Vector)> {
        let (handle, at, target) = self.held()?;
        let index = self.described.iter().position(|&h| h == handle)?;
        Some((index, from_rapier(at), from_rapier(target)))
    }

    fn set_rigid_material(
        &mut self,
        index: usize,
        density: Option<f32>,
        friction: Option<f32>,
    ) -> Result<(), CouplingError> {
        let handle = *self
            .described
            .get(index)
            .ok_or(CouplingError::NoRigidBody(index as u32, 0))?;
        self.set_material(handle, density, friction)
    }

    fn remove_rigid(&mut self, index: usize) -> bool {
        match self.described.get(index) {
            Some(&handle) => self.remove_rigid_body(handle),
            None => false,
        }
    }

    fn rigid_moving(&self) -> bool {
        self.rapier().bodies.iter().any(|(_, rb)| {
            !rb.is_fixed()
                && !rb.is_sleeping()
                && (rb.linvel().length() > 0.0 || spin_speed(rb.angvel(), 1.0) > 0.0)
        })
    }
}
