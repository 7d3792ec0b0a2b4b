//! Which links break: the strain and bend tests, cuts and blades.
//!
//! # Design
//!
//! After every step of a world, each body with fracture limits tests all its unbroken links in
//! one pass: a link `[i, j]` is over its strain when `|x_j − x_i|² > (1 + s)² |Sp (q_j − q_i)|²`
//! (no square root unless it is), and, with the bend test on, over its bend when the rotations
//! of the regions of `i` and `j` differ by more than the limit (`cos θ = (tr(R_iᵀ R_j) − N + 2) / 2`).
//! A link over a limit scores the larger of stretch / strain and bend / limit. The pass runs on
//! fixed chunks of links (in parallel for large bodies); each chunk lists its candidates, and the
//! lists are joined in chunk order, sorted by score (highest first) and then by link index, and cut
//! to `max_breaks_per_step`: the same links break for any thread count.
//!
//! Cuts and blades are not limited: every link they cross breaks.

use crate::body::Body;
use crate::dim::Dim;
use crate::error::Error;
use crate::world::Obstacle;

use super::{Cut, Fracture, Links};

/// The strain test's working space, kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct BreakScratch {
    /// Per chunk of links: `(score, link index)` of the links over a limit.
    chunks: Vec<Vec<(f32, u32)>>,
    /// The chosen links, by index.
    chosen: Vec<u32>,
}

impl BreakScratch {
    /// Heap bytes held.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.chunks.capacity() * std::mem::size_of::<Vec<(f32, u32)>>() + self.chosen.capacity() * 4
    }
}

impl<D: Dim> Body<D> {
    /// The fracture limits, if the body breaks by itself.
    pub fn fracture(&self) -> Option<Fracture> {
        self.material.fracture
    }

    /// Gives the body fracture limits (`Some`: its links break past them, after every step of a
    /// [`World`](crate::World)), or takes them away (`None`: it breaks only where it is cut).
    /// Links it already lost stay broken.
    ///
    /// ```
    /// use softbody::{BodyBuilder, Builtin, Dim2, Mode, World};
    /// use softbody::fracture::Fracture;
    /// let mut bar = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle { width: 12, height: 2 }).unwrap()
    ///     .mode(Mode::Continuous).build().unwrap();
    /// bar.set_fracture(Some(Fracture::new(0.3, 0.0, 64, 2).unwrap())).unwrap();
    /// // Pull the two ends apart fast: the middle tears.
    /// let v: Vec<_> = bar.positions().iter().map(|p| [p.x.signum() * 400.0, 0.0].into()).collect();
    /// bar.set_velocities(&v).unwrap();
    /// let mut world = World::new(0.02).unwrap();
    /// world.add(bar);
    /// for _ in 0..20 {
    ///     world.step().unwrap();
    /// }
    /// assert!(world.bodies().len() >= 2, "in pieces");
    /// ```
    ///
    /// # Errors
    /// As [`Fracture::validate`]; the body is unchanged.
    pub fn set_fracture(&mut self, fracture: Option<Fracture>) -> Result<(), Error> {
        if let Some(f) = &fracture {
            f.validate()?;
            self.ensure_links();
        }
        self.material.fracture = fracture;
        Ok(())
    }

    /// The body's links, once it has them (with fracture limits, or after its first cut).
    pub fn links(&self) -> Option<&Links> {
        self.links.as_deref()
    }

    /// Links broken over the body's life (see [`Links::broken_total`]; 0 for a body that never
    /// had links).
    pub fn broken_links(&self) -> u64 {
        self.links.as_ref().map_or(0, |l| l.broken_total())
    }

    /// Builds the links if the body has none yet.
    pub(crate) fn ensure_links(&mut self) {
        if self.links.is_none() {
            let links = match &self.lattice {
                Some(l) => Links::on_lattice(l, D::N),
                None => Links::near::<D>(self.rest.offsets(), self.link_reach()),
            };
            self.links = Some(Box::new(links));
        }
    }

    /// The rest distance within which two particles of the body are linked: a little over √N
    /// spacings on a lattice (its neighbours, corners included), [`POINT_REACH`] spacings in a
    /// point set. [`Links::near`] with it gives the body's links from its rest positions.
    ///
    /// [`POINT_REACH`]: super::links::POINT_REACH
    pub fn link_reach(&self) -> f32 {
        match &self.lattice {
            Some(_) => (D::N as f32).sqrt() * 1.01 * self.spacing,
            None => super::links::POINT_REACH[D::N - 2] * self.spacing,
        }
    }

    /// Breaks the links past the body's fracture limits, at most
    /// [`Fracture::max_breaks_per_step`], the most strained first; returns how many broke. A
    /// [`World`](crate::World) does this after every step; then [`Body::split`] gives the pieces.
    pub fn break_links(&mut self) -> usize {
        let (Some(fracture), Some(links)) = (self.material.fracture, self.links.as_deref_mut())
        else {
            return 0;
        };
        let x = &self.particles.positions;
        let q = self.rest.offsets();
        let plastic = self
            .material
            .plasticity
            .is_some()
            .then(|| D::narrow_matrix(self.fit.plastic));
        let k2 = (1.0 + fracture.strain) * (1.0 + fracture.strain);
        let bend = self
            .regions
            .as_deref()
            .filter(|_| fracture.rotation > 0.0)
            .map(|r| (r, libm::cos(f64::from(fracture.rotation))));
        let pairs = links.pairs();
        let scratch = &mut self.scratch.breaks;
        crate::parallel::map_chunks(pairs.len(), &mut scratch.chunks, |s, e| {
            let mut over = Vec::new();
            for (k, &[i, j]) in pairs[s..e].iter().enumerate() {
                let (i, j) = (i as usize, j as usize);
                let d = x[j] - x[i];
                let r = match plastic {
                    Some(sp) => sp * (q[j] - q[i]),
                    None => q[j] - q[i],
                };
                let (d2, r2) = (D::length_squared(d), D::length_squared(r));
                let mut score = 0.0f32;
                if d2 > k2 * r2 {
                    score = ((d2 / r2).sqrt() - 1.0) / fracture.strain;
                }
                if let Some((regions, cos_limit)) = bend {
                    let ri = D::rotation_matrix(regions.rotation_at(i));
                    let rj = D::rotation_matrix(regions.rotation_at(j));
                    let trace: f64 = (0..D::N)
                        .map(|a| {
                            (0..D::N)
                                .map(|b| D::dmat_get(ri, b, a) * D::dmat_get(rj, b, a))
                                .sum::<f64>()
                        })
                        .sum();
                    let cos = ((trace - (D::N as f64 - 2.0)) * 0.5).clamp(-1.0, 1.0);
                    if cos < cos_limit {
                        let angle = libm::acos(cos) as f32;
                        score = score.max(angle / fracture.rotation);
                    }
                }
                if score > 0.0 {
                    over.push((score, (s + k) as u32));
                }
            }
            over
        });
        let chosen = &mut scratch.chosen;
        chosen.clear();
        let mut all: Vec<(f32, u32)> = Vec::new();
        for c in &scratch.chunks {
            all.extend_from_slice(c);
        }
        if all.is_empty() {
            return 0;
        }
        all.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        all.truncate(fracture.max_breaks_per_step as usize);
        chosen.extend(all.iter().map(|&(_, k)| k));
        chosen.sort_unstable();
        links.break_at(chosen)
    }

    /// Breaks every link of the body that crosses `cut` (building the links first if the body has
    /// none); returns how many broke. [`Body::split`] then gives the pieces.
    pub fn cut(&mut self, cut: &Cut<D>) -> usize {
        self.ensure_links();
        let x = &self.particles.positions;
        let links = self.links.as_deref_mut().expect("built above");
        links.break_where(|[i, j]| cut.crosses(x[i as usize], x[j as usize]))
    }

    /// Breaks every link that the blade `obstacle` passes through; returns how many broke.
    pub(crate) fn cut_by(&mut self, obstacle: &Obstacle<D>) -> usize {
        let x = &self.particles.positions;
        let Some(links) = self.links.as_deref_mut() else {
            return 0;
        };
        links.break_where(|[i, j]| obstacle.separates(x[i as usize], x[j as usize]))
    }
}
