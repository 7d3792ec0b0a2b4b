//! Pieces: a body that no unbroken link holds together falls apart into bodies of its own.
//!
//! # Design
//!
//! [`Body::split`] finds the connected pieces of the unbroken links (union–find, each piece
//! numbered by its first particle). The body keeps the piece of its particle 0 and its place (in a
//! world, its index); every other piece becomes a new body, in the order of its first particle.
//! A piece is a body in full: its rest shape is its particles' rest positions (so its rest centre
//! of mass is its own), its lattice is cut to its own box, its regions are rebuilt over it, and it
//! keeps the plastic state, the material, the mode, the positions and the velocities its
//! particles had — so momentum and angular momentum pass through a break unchanged. Pieces
//! smaller than [`Fracture::min_piece`](super::Fracture::min_piece) become debris: one body per
//! particle, which falls and collides but has no shape. No particle is ever dropped, so every
//! particle of the body as built can be found again ([`Origin`]).

use crate::body::{Body, BodyState};
use crate::dim::Dim;
use crate::dynamics::Mode;
use crate::shape::write_goals;

/// Where the particles of a piece came from: the body as it was first built, before anything broke.
#[derive(Clone, Debug, PartialEq)]
pub struct Origin<D: Dim> {
    /// Each particle's index in that body.
    pub particles: Vec<u32>,
    /// The box of that body's rest positions, `[lowest, highest]` corner: the frame its texture
    /// was laid in, so that a piece keeps its part of the picture.
    pub rest_bounds: [D::Vector; 2],
}

impl<D: Dim> Body<D> {
    /// The body's key in its [`World`](crate::World): given when it was added, and kept by every
    /// piece that breaks off it (0 for a body never added to a world).
    pub fn key(&self) -> u64 {
        self.key
    }

    /// Where the particles of a piece came from (`None` for a body that never broke).
    pub fn origin(&self) -> Option<&Origin<D>> {
        self.origin.as_deref()
    }

    /// The index particle `i` had in the body as first built.
    pub fn original_index(&self, i: usize) -> usize {
        self.origin.as_ref().map_or(i, |o| o.particles[i] as usize)
    }

    /// The box of the rest positions of the body as first built (see [`Origin::rest_bounds`]).
    pub fn rest_bounds(&self) -> [D::Vector; 2] {
        if let Some(o) = &self.origin {
            return o.rest_bounds;
        }
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for i in 0..self.len() {
            let p = self.rest.position(i);
            for a in 0..D::N {
                lo[a] = lo[a].min(D::component(p, a));
                hi[a] = hi[a].max(D::component(p, a));
            }
        }
        [D::from_slice(&lo), D::from_slice(&hi)]
    }

    /// If links broke since the last look and the body is no longer held together, it keeps the
    /// piece of its particle 0 and returns the others as bodies of their own (see the module
    /// docs); otherwise it returns nothing (and, if links broke, rebuilds its regions so that no
    /// region reaches across a crack).
    pub fn split(&mut self) -> Vec<Body<D>> {
        let Some(links) = self.links.as_deref_mut() else {
            return Vec::new();
        };
        if !links.fresh {
            return Vec::new();
        }
        links.fresh = false;
        let n = self.particles.len();
        let (label, count) = links.pieces(n);
        if count == 1 {
            if let Some(w) = self.material.regions
                && let Ok(regions) = self.build_regions(Some(w))
            {
                self.regions = regions;
                self.fit.forget();
            }
            return Vec::new();
        }
        let min_piece = self.material.fracture.unwrap_or_default().min_piece as usize;
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (i, &l) in label.iter().enumerate() {
            members[l as usize].push(i as u32);
        }
        let mut groups: Vec<Vec<u32>> = Vec::with_capacity(count);
        for m in members {
            if m.len() < min_piece {
                groups.extend(m.into_iter().map(|i| vec![i]));
            } else {
                groups.push(m);
            }
        }
        let total = self.broken_links();
        let pieces: Vec<Body<D>> = groups[1..].iter().map(|g| self.piece(g, 0)).collect();
        let mut first = self.piece(&groups[0], total);
        first.stats = std::mem::take(&mut self.stats);
        *self = first;
        pieces
    }

    /// The body of the particles `members` (ascending), its life count of broken links `total`.
    fn piece(&self, members: &[u32], total: u64) -> Body<D> {
        let mut map = vec![u32::MAX; self.len()];
        for (k, &i) in members.iter().enumerate() {
            map[i as usize] = k as u32;
        }
        let pick = |v: &[D::Vector]| -> Vec<D::Vector> {
            members.iter().map(|&i| v[i as usize]).collect()
        };
        let rest_positions: Vec<D::Vector> = members
            .iter()
            .map(|&i| self.rest.position(i as usize))
            .collect();
        let masses = self
            .rest
            .masses()
            .map(|m| members.iter().map(|&i| m[i as usize]).collect());
        let rest = crate::RestShape::new(&rest_positions, masses)
            .expect("a piece of a body has finite rest positions and positive masses");
        let lattice = self.lattice.as_ref().map(|l| l.crop(members));
        let mut body = Body::from_rest(rest, self.spacing, self.activation.tolerance, lattice);
        body.particles.positions = pick(&self.particles.positions);
        body.particles.velocities = pick(&self.particles.velocities);
        body.particles.goals = pick(&self.particles.goals);
        if self.particles.previous.len() == self.len() {
            body.particles.previous = pick(&self.particles.previous);
        }
        body.material = self.material;
        body.acceleration = self.acceleration;
        body.fit.plastic = self.fit.plastic;
        body.activation = self.activation;
        body.activation.calm_steps = 0;
        body.pin = self
            .pin
            .and_then(|(i, target)| (map[i] != u32::MAX).then_some((map[i] as usize, target)));
        body.links = self
            .links
            .as_ref()
            .map(|l| Box::new(l.subset(&map, total).measured::<D>(body.rest.offsets())));
        body.key = self.key;
        body.origin = Some(Box::new(Origin {
            particles: members
                .iter()
                .map(|&i| self.original_index(i as usize) as u32)
                .collect(),
            rest_bounds: self.rest_bounds(),
        }));
        if let Some(w) = self.material.regions {
            match body.build_regions(Some(w)) {
                Ok(regions) => body.regions = regions,
                // Too small for regions of this width: the piece is one region.
                Err(_) => body.material.regions = None,
            }
        }
        // Its own pose; a settling piece settles to it.
        body.fit.pose = body.fit();
        if body.activation.mode == Mode::Release {
            body.fit.goal_bias = write_goals(
                &body.fit.pose,
                &body.rest,
                &mut body.particles.goals,
                &mut body.scratch.fit,
            );
        }
        if !matches!(body.activation.state, BodyState::Deforming) {
            body.activation.state = BodyState::Moving;
        }
        body
    }
}

#[cfg(test)]
mod tests {
    use crate::fracture::Cut;
    use crate::{Blueprint, BodyBuilder, Dim2};
    use glam::Vec2;

    #[test]
    fn regions_drop_what_a_crack_cuts_off() {
        let bp = Blueprint::parse(&"##########\n".repeat(4)).unwrap();
        let mut body = BodyBuilder::<Dim2>::blueprint(&bp)
            .spacing(6.0)
            .build()
            .unwrap();
        body.set_regions(Some(1)).unwrap();
        // A notch from the top down to the last row, between the columns at x = −3 and 3.
        let notch = Cut::segment(Vec2::new(0.0, 40.0), Vec2::new(0.0, -6.0)).unwrap();
        assert!(body.cut(&notch) > 0);
        assert!(
            body.split().is_empty(),
            "still one piece: the last row holds"
        );
        let regions = body.regions.as_deref().unwrap();
        assert!(!regions.is_lattice(), "rebuilt cluster by cluster");
        let x = |i: u32| body.rest.position(i as usize);
        for r in 0..body.len() {
            let list = regions.members(r);
            assert!(list.contains(&(r as u32)));
            let (cx, cy) = (x(r as u32).x, x(r as u32).y);
            for &j in list {
                let p = x(j);
                assert!(
                    (p.x - cx).abs() < 6.5 && (p.y - cy).abs() < 6.5,
                    "within the box"
                );
                // A region two rows above the last cannot reach round the notch's end within its
                // box, so it stays on its own side.
                if cy > 0.0 {
                    assert_eq!(p.x.signum(), cx.signum(), "region {r} reaches across");
                }
            }
        }
        // Across the last row, regions still join the two sides.
        let bottom = (0..body.len() as u32)
            .find(|&i| x(i).y < -6.0 && (x(i).x - 3.0).abs() < 0.1)
            .unwrap();
        assert!(
            regions
                .members(bottom as usize)
                .iter()
                .any(|&j| x(j).x < 0.0)
        );
    }
}
