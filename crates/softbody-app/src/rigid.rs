//! The rigid bodies beside a soft world, in the app and in `softbody render`: Rapier's world
//! coupled to it (native builds), stepped with it, outlined, and handled by the pointer.
//!
//! The web build has no Rapier: there [`Rigid`] is always empty, a scene with rigid bodies is
//! refused, and dropping one says why.

use softbody::World;
use softbody_render::{Polyline, Rgba, Style};
use softbody_scene::{SceneDim, SceneOf};

#[cfg(not(target_arch = "wasm32"))]
use softbody_rapier::{CouplingOf, RigidBodyDesc, RigidKind, RigidShape};

/// The shape of a rigid body dropped into the world.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DropShape {
    /// A square (2D) or cube (3D).
    Box,
    /// A disc (2D) or sphere (3D).
    Ball,
}

impl DropShape {
    /// Every shape, for the panel.
    pub const ALL: [DropShape; 2] = [DropShape::Box, DropShape::Ball];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            DropShape::Box => "box",
            DropShape::Ball => "ball",
        }
    }
}

/// What a dropped rigid body is made of, in world units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DropSpec {
    /// Its shape.
    pub shape: DropShape,
    /// Half its side (box) or its radius (ball), world units.
    pub size: f32,
    /// Mass per unit area (2D) or volume (3D).
    pub density: f32,
    /// Friction coefficient of its surface.
    pub friction: f32,
}

/// A highlight colour: `c` lightened halfway to white.
#[cfg(not(target_arch = "wasm32"))]
fn lighter(c: Rgba) -> Rgba {
    let up = |v: u8| v + (255 - v) / 2;
    let [r, g, b, _] = c.0;
    Rgba::rgb(up(r), up(g), up(b))
}

/// What a save needs of the rigid bodies: which came from the scene, which were dropped since
/// (and where), the panel's material, and where each is now.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct SavedRigid {
    /// The first this many rigid bodies are the scene's own, in its order.
    pub scene_bodies: usize,
    /// The bodies dropped since, each as made and where it was dropped.
    pub dropped: Vec<(DropSpec, Vec<f32>)>,
    /// The density (of the dynamic bodies) and friction the panel gave them all, if it did.
    pub material: (Option<f32>, Option<f32>),
    /// Each body's position, rotation, velocity and angular velocity now, as numbers.
    pub now: Vec<[Vec<f32>; 4]>,
}

#[cfg(not(target_arch = "wasm32"))]
/// A world's rigid bodies: Rapier's world coupled to it, from its first rigid body on.
pub(crate) struct Rigid<D: SceneDim> {
    coupling: Option<D::Coupling>,
    /// The scene's rigid bodies still there, the dropped ones and the panel's material.
    saved: SavedRigid,
}

#[cfg(not(target_arch = "wasm32"))]
impl<D: SceneDim> Default for Rigid<D> {
    fn default() -> Self {
        Self {
            coupling: None,
            saved: SavedRigid::default(),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl<D: SceneDim> std::fmt::Debug for Rigid<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rigid")
            .field("bodies", &self.count())
            .finish()
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl<D: SceneDim> Rigid<D> {
    /// A scene's rigid bodies and attachments, coupled to its world.
    pub(crate) fn of(scene: &SceneOf<D>) -> Result<Self, String> {
        let coupling = if scene.rigid.is_empty() {
            None
        } else {
            Some(scene.coupling().map_err(|e| e.to_string())?)
        };
        let saved = SavedRigid {
            scene_bodies: scene.rigid.bodies.len(),
            ..SavedRigid::default()
        };
        Ok(Self { coupling, saved })
    }

    /// What a save needs of the rigid bodies.
    pub(crate) fn saved(&self) -> SavedRigid {
        let now = self
            .states()
            .into_iter()
            .map(|s| [s.position, s.rotation, s.velocity, s.angular_velocity]);
        SavedRigid {
            now: now.collect(),
            ..self.saved.clone()
        }
    }

    /// How many rigid bodies there are.
    pub(crate) fn count(&self) -> usize {
        self.coupling.as_ref().map_or(0, CouplingOf::rigid_count)
    }

    /// Whether the world steps coupled to Rapier's (rigid bodies, or attachments without one, or
    /// a coupling whose bodies were all removed): then it steps through the coupling.
    pub(crate) fn is_coupled(&self) -> bool {
        self.coupling.is_some()
    }

    /// `n` steps of `world`, the rigid bodies with it.
    pub(crate) fn step(&mut self, world: &mut World<D>, n: u64) -> Result<(), String> {
        match &mut self.coupling {
            Some(c) => (0..n).try_for_each(|_| c.step(world).map_err(|e| e.to_string())),
            None => world.step_many(n).map_err(|e| e.to_string()),
        }
    }

    /// Each rigid body's outline and colour: dynamic bodies in the particles' colour, fixed and
    /// kinematic ones in the obstacles', rigid body `hovered` lighter; and the held body's pull,
    /// from the point held to the pointer.
    pub(crate) fn outlines(
        &self,
        style: &Style,
        hovered: Option<usize>,
    ) -> Vec<(Vec<Polyline>, Rgba)> {
        let Some(c) = &self.coupling else {
            return Vec::new();
        };
        let mut out: Vec<_> = c
            .outlines()
            .into_iter()
            .map(|o| {
                let color = if o.kind == RigidKind::Dynamic {
                    style.particle
                } else {
                    style.obstacle.with_alpha(255)
                };
                let color = if o.index.is_some() && o.index == hovered {
                    lighter(color)
                } else {
                    color
                };
                (o.lines, color)
            })
            .collect();
        if let Some((_, at, target)) = c.held_rigid() {
            let point = |v: D::Vector| (0..D::N).map(|i| D::component(v, i)).collect();
            out.push((
                vec![(vec![point(at), point(target)], false)],
                style.highlight,
            ));
        }
        out
    }

    /// Drops a dynamic rigid body made as `spec` says, centred at `at`, into `world`'s Rapier
    /// side (made now if there is none, mirroring the world's walls and obstacles). Returns its
    /// index.
    pub(crate) fn drop_at(
        &mut self,
        world: &World<D>,
        spec: &DropSpec,
        at: D::Vector,
    ) -> Result<usize, String> {
        let shape = match spec.shape {
            DropShape::Box => RigidShape::Cuboid {
                half: vec![spec.size; D::N],
            },
            DropShape::Ball => RigidShape::Ball { radius: spec.size },
        };
        let mut desc = RigidBodyDesc::new(RigidKind::Dynamic, shape, D::N);
        desc.position = (0..D::N).map(|i| D::component(at, i)).collect();
        desc.density = Some(spec.density);
        desc.friction = spec.friction;
        let c = self.coupling.get_or_insert_with(|| {
            let mut c = D::Coupling::default();
            c.mirror(world, true);
            c
        });
        let index = c.add_rigid(&desc).map_err(|e| e.to_string())?;
        self.saved.dropped.push((*spec, desc.position));
        Ok(index)
    }

    /// The rigid body under the pointer and where it is met (see [`CouplingOf::pick_rigid`]).
    pub(crate) fn pick(
        &self,
        origin: D::Vector,
        dir: D::Vector,
        radius: f32,
    ) -> Option<(usize, D::Vector)> {
        self.coupling.as_ref()?.pick_rigid(origin, dir, radius)
    }

    /// Takes hold of rigid body `index` by the world point `at`.
    pub(crate) fn hold(&mut self, index: usize, at: D::Vector) -> Result<(), String> {
        let c = self.coupling.as_mut().ok_or("there are no rigid bodies")?;
        if c.rigid_kind(index) == Some(RigidKind::Fixed) {
            return Err("a fixed rigid body stays where it is".to_string());
        }
        c.hold_rigid(index, at).map_err(|e| e.to_string())
    }

    /// Pulls the held point to `target`.
    pub(crate) fn drag(&mut self, target: D::Vector) {
        if let Some(c) = &mut self.coupling {
            c.drag_rigid(target);
        }
    }

    /// Lets go of the held rigid body.
    pub(crate) fn let_go(&mut self) {
        if let Some(c) = &mut self.coupling {
            c.let_go_rigid();
        }
    }

    /// The held rigid body: its index, the held point and the target.
    pub(crate) fn held(&self) -> Option<(usize, D::Vector, D::Vector)> {
        self.coupling.as_ref()?.held_rigid()
    }

    /// Gives every dynamic rigid body `density` and every rigid body `friction` (`None` keeps
    /// them).
    pub(crate) fn set_material(
        &mut self,
        density: Option<f32>,
        friction: Option<f32>,
    ) -> Result<(), String> {
        let Some(c) = &mut self.coupling else {
            return Ok(());
        };
        for i in 0..c.rigid_count() {
            let density = density.filter(|_| c.rigid_kind(i) == Some(RigidKind::Dynamic));
            c.set_rigid_material(i, density, friction)
                .map_err(|e| e.to_string())?;
        }
        let m = &mut self.saved.material;
        *m = (density.or(m.0), friction.or(m.1));
        Ok(())
    }

    /// Removes every rigid body (and the attachments to them); what is pinned in place stays.
    pub(crate) fn clear(&mut self) {
        if let Some(c) = &mut self.coupling {
            while c.remove_rigid(0) {}
        }
        self.saved = SavedRigid::default();
    }

    /// Whether any rigid body is moving.
    pub(crate) fn is_moving(&self) -> bool {
        self.coupling.as_ref().is_some_and(CouplingOf::rigid_moving)
    }

    /// Each rigid body's state, in the order added.
    pub(crate) fn states(&self) -> Vec<softbody_rapier::RigidState> {
        self.coupling.as_ref().map_or_else(Vec::new, |c| {
            (0..c.rigid_count())
                .filter_map(|i| c.rigid_state(i))
                .collect()
        })
    }

    /// The last step's Rapier and coupling seconds and particle–collider contacts, when there
    /// are rigid bodies.
    pub(crate) fn times(&self) -> Option<(f64, f64, u64)> {
        let s = self.coupling.as_ref()?.coupling_stats();
        Some((s.rapier, s.coupling, s.contacts))
    }
}

/// No rigid bodies in the web build.
#[cfg(target_arch = "wasm32")]
pub(crate) struct Rigid<D: SceneDim>(std::marker::PhantomData<D>);

#[cfg(target_arch = "wasm32")]
const NOT_HERE: &str = "rigid bodies run in the desktop app, not yet in the web page";

#[cfg(target_arch = "wasm32")]
impl<D: SceneDim> Default for Rigid<D> {
    fn default() -> Self {
        Self(std::marker::PhantomData)
    }
}

#[cfg(target_arch = "wasm32")]
impl<D: SceneDim> std::fmt::Debug for Rigid<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Rigid")
    }
}

#[cfg(target_arch = "wasm32")]
#[allow(clippy::unused_self)]
impl<D: SceneDim> Rigid<D> {
    pub(crate) fn of(scene: &SceneOf<D>) -> Result<Self, String> {
        if scene.rigid.is_empty() {
            Ok(Self::default())
        } else {
            Err(NOT_HERE.to_string())
        }
    }

    pub(crate) fn count(&self) -> usize {
        0
    }

    pub(crate) fn is_coupled(&self) -> bool {
        false
    }

    pub(crate) fn saved(&self) -> SavedRigid {
        SavedRigid::default()
    }

    pub(crate) fn step(&mut self, world: &mut World<D>, n: u64) -> Result<(), String> {
        world.step_many(n).map_err(|e| e.to_string())
    }

    pub(crate) fn outlines(&self, _: &Style, _: Option<usize>) -> Vec<(Vec<Polyline>, Rgba)> {
        Vec::new()
    }

    pub(crate) fn drop_at(
        &mut self,
        _: &World<D>,
        _: &DropSpec,
        _: D::Vector,
    ) -> Result<usize, String> {
        Err(NOT_HERE.to_string())
    }

    pub(crate) fn pick(&self, _: D::Vector, _: D::Vector, _: f32) -> Option<(usize, D::Vector)> {
        None
    }

    pub(crate) fn hold(&mut self, _: usize, _: D::Vector) -> Result<(), String> {
        Err(NOT_HERE.to_string())
    }

    pub(crate) fn drag(&mut self, _: D::Vector) {}

    pub(crate) fn let_go(&mut self) {}

    pub(crate) fn held(&self) -> Option<(usize, D::Vector, D::Vector)> {
        None
    }

    pub(crate) fn set_material(&mut self, _: Option<f32>, _: Option<f32>) -> Result<(), String> {
        Ok(())
    }

    pub(crate) fn clear(&mut self) {}

    pub(crate) fn is_moving(&self) -> bool {
        false
    }

    pub(crate) fn times(&self) -> Option<(f64, f64, u64)> {
        None
    }
}
