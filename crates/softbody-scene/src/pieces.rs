//! Writing a world's bodies back into a scene: positions and, for a body that broke, its pieces.
//!
//! A scene's bodies enter a fresh world in order, so body `i` of the scene has the world key
//! `i + 1` ([`World::add`]); a body that broke is every world body of that key. Its scene entry
//! gets the positions of all its particles, in the scene's order, and one tiny cut per broken link
//! — a segment (a small blade in 3D) across the link a quarter of the way along, where no other
//! link passes — so that reading the scene back breaks exactly the links that were broken.

use softbody::fracture::Links;
use softbody::{Body, Dim, World};

use crate::convert::shortest;
use crate::physics::coords;
use crate::spec::{CutSpec, SceneSpec};

/// Puts every body's current positions into `spec` when `deformed` (the drags are then in the
/// positions), and, for a body that broke, always its positions and its broken links as cuts.
pub fn put_bodies<D: Dim>(spec: &mut SceneSpec, world: &World<D>, deformed: bool) {
    for (i, entry) in spec.bodies.iter_mut().enumerate() {
        let parts: Vec<&Body<D>> = world
            .pieces_of(i as u64 + 1)
            .map(|k| &world.bodies()[k])
            .collect();
        if parts.is_empty() {
            continue;
        }
        let broke = parts.len() > 1
            || parts[0].origin().is_some()
            || parts[0].links().is_some_and(|l| !l.broken().is_empty());
        if !(deformed || broke) {
            continue;
        }
        let n: usize = parts.iter().map(|b| b.len()).sum();
        let mut x = vec![D::zero(); n];
        let mut rest = vec![D::zero(); n];
        for b in &parts {
            for k in 0..b.len() {
                x[b.original_index(k)] = b.positions()[k];
                rest[b.original_index(k)] = b.rest().position(k);
            }
        }
        entry.positions = Some(x.iter().map(|&p| coords::<D>(p)).collect());
        entry.drags.clear();
        if broke {
            entry.cuts = broken_links(&parts, &rest)
                .into_iter()
                .map(|(a, b)| tiny_cut::<D>(x[a], x[b]))
                .collect();
        }
    }
}

/// The links of the body the pieces were that are broken now, as pairs of scene indices.
fn broken_links<D: Dim>(parts: &[&Body<D>], rest: &[D::Vector]) -> Vec<(usize, usize)> {
    let all = Links::near::<D>(rest, parts[0].link_reach());
    let mut whole: Vec<[u32; 2]> = Vec::new();
    for b in parts {
        if let Some(l) = b.links() {
            for &[i, j] in l.pairs() {
                let (i, j) = (b.original_index(i as usize), b.original_index(j as usize));
                whole.push([i.min(j) as u32, i.max(j) as u32]);
            }
        } else {
            // A piece without links (never happens for a piece, but a body may have none): all
            // its pairs hold.
            return Vec::new();
        }
    }
    whole.sort_unstable();
    all.pairs()
        .iter()
        .filter(|p| whole.binary_search(p).is_err())
        .map(|&[i, j]| (i as usize, j as usize))
        .collect()
}

/// A cut across the link from `a` to `b` only: short, a quarter of the way along it.
fn tiny_cut<D: Dim>(a: D::Vector, b: D::Vector) -> CutSpec {
    let d = b - a;
    let len = D::length_squared(d).sqrt().max(1e-6);
    let u = d * (1.0 / len);
    let at = a + d * 0.25;
    let h = 0.05 * len;
    if D::N == 2 {
        let perp = D::from_slice(&[-D::component(u, 1), D::component(u, 0)]);
        CutSpec {
            from: Some(coords::<D>(at - perp * h)),
            to: Some(coords::<D>(at + perp * h)),
            ..CutSpec::default()
        }
    } else {
        CutSpec {
            point: Some(coords::<D>(at)),
            normal: Some(coords::<D>(u)),
            half_size: Some([shortest(h), shortest(h)]),
            ..CutSpec::default()
        }
    }
}
