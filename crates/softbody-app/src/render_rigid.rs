//! The rigid bodies of a scene being rendered: Rapier's world coupled to the scene's, stepped
//! with it, and outlined (native builds; the web build has no Rapier and renders no such scene).

use softbody::World;
use softbody_render::{Polyline, Rgba, Style};
use softbody_scene::{SceneDim, SceneOf};

#[cfg(not(target_arch = "wasm32"))]
use softbody_rapier::{CouplingOf, RigidKind};

#[cfg(not(target_arch = "wasm32"))]
/// A scene's rigid bodies while it is filmed: Rapier's world coupled to the scene's, when the
/// scene has any.
pub(crate) struct Rigid<D: SceneDim> {
    coupling: Option<D::Coupling>,
}

#[cfg(not(target_arch = "wasm32"))]
impl<D: SceneDim> Rigid<D> {
    pub(crate) fn of(scene: &SceneOf<D>) -> Result<Self, String> {
        let coupling = if scene.rigid.is_empty() {
            None
        } else {
            Some(scene.coupling().map_err(|e| e.to_string())?)
        };
        Ok(Self { coupling })
    }

    /// `n` steps of `world`, the rigid bodies with it.
    pub(crate) fn step(&mut self, world: &mut World<D>, n: u64) -> Result<(), String> {
        match &mut self.coupling {
            Some(c) => (0..n).try_for_each(|_| c.step(world).map_err(|e| e.to_string())),
            None => world.step_many(n).map_err(|e| e.to_string()),
        }
    }

    /// Each rigid body's outline and colour: dynamic bodies in the particles' colour, fixed and
    /// kinematic ones in the obstacles'.
    pub(crate) fn outlines(&self, style: &Style) -> Vec<(Vec<Polyline>, Rgba)> {
        self.coupling.as_ref().map_or_else(Vec::new, |c| {
            c.outlines()
                .into_iter()
                .map(|o| {
                    let color = if o.kind == RigidKind::Dynamic {
                        style.particle
                    } else {
                        style.obstacle.with_alpha(255)
                    };
                    (o.lines, color)
                })
                .collect()
        })
    }
}

/// No rigid bodies in the web build.
#[cfg(target_arch = "wasm32")]
pub(crate) struct Rigid<D: SceneDim>(std::marker::PhantomData<D>);

#[cfg(target_arch = "wasm32")]
impl<D: SceneDim> Rigid<D> {
    pub(crate) fn of(scene: &SceneOf<D>) -> Result<Self, String> {
        if scene.rigid.is_empty() {
            Ok(Self(std::marker::PhantomData))
        } else {
            Err("rigid bodies are not in the web build".to_string())
        }
    }

    pub(crate) fn step(&mut self, world: &mut World<D>, n: u64) -> Result<(), String> {
        world.step_many(n).map_err(|e| e.to_string())
    }

    pub(crate) fn outlines(&self, _: &Style) -> Vec<(Vec<Polyline>, Rgba)> {
        Vec::new()
    }
}
