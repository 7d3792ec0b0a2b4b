//! A contact patch: where one body touches one surface (a wall, an obstacle) or one other body,
//! summed over a substep.
//!
//! # Design
//!
//! The collision stages push particles out of what they touch, particle by particle. Each push of
//! a particle of mass `m` by `s` along the normal `n` is a normal impulse `m s / h` over the
//! substep `h`. The patch adds those up: the total (the body's whole normal impulse on that
//! surface, the weight of every row above the contact included), and its impulse-weighted point,
//! normal and surface displacement. Contacts that came in faster than a resting contact does also
//! add their mass and incoming speed, for restitution. The contact response
//! (`world::contact_response`) then applies Coulomb friction and restitution to the body as a
//! whole, from these sums.

use crate::dim::Dim;

/// Parts a patch is split into: 2 in 2D, 4 in 3D. A contact falls in the part on its side of the
/// body's centre along each axis across its normal, so the response sees where along the contact
/// the weight bears — a contact manifold — and the normal force can keep a tall body from
/// tipping, which one mean point cannot.
pub(crate) const fn parts<D: Dim>() -> usize {
    1 << (D::N - 1)
}

/// The part of a patch for a contact at offset `d` from its body's centre, of normal `n`, and how
/// far out across the normal it lies (the sum of `|d|` along the axes across it).
#[inline]
pub(crate) fn part<D: Dim>(d: D::Vector, n: D::Vector) -> (usize, f32) {
    let mut axis = 0;
    let mut most = -1.0f32;
    for k in 0..D::N {
        let c = D::component(n, k).abs();
        if c > most {
            most = c;
            axis = k;
        }
    }
    let mut q = 0;
    let mut reach = 0.0;
    for (bit, k) in (0..D::N).filter(|&k| k != axis).enumerate() {
        let c = D::component(d, k);
        if c >= 0.0 {
            q |= 1 << bit;
        }
        reach += c.abs();
    }
    (q, reach)
}

/// The sums of one contact patch over a substep.
#[derive(Copy, Clone, Debug)]
pub(crate) struct PatchSum<D: Dim> {
    /// `Σ m s`: the normal impulse times the substep (mass × world units).
    pub push: f64,
    /// `Σ m s x`: the point, weighted by the push.
    pub at: D::DVector,
    /// The contact farthest out across the normal: where the part bears at the edge of the
    /// contact, the point the response acts at (as a rigid box is held at its corners).
    pub far: D::DVector,
    /// How far out `far` lies (negative while the patch is empty).
    pub reach: f32,
    /// `Σ m s n`: the normal (pointing into the body pushed), weighted by the push.
    pub normal: D::DVector,
    /// `Σ m s u`: the surface's own displacement over the substep at the contacts, weighted by the
    /// push (zero for walls; the other body's motion is taken from its rigid motion instead).
    pub carried: D::DVector,
    /// `Σ m` over the contacts that came in fast (above the resting threshold).
    pub fast_mass: f64,
    /// `Σ m w` over those contacts, `w` their incoming normal speed (world units/s).
    pub fast_speed: f64,
}

impl<D: Dim> Default for PatchSum<D> {
    fn default() -> Self {
        Self {
            push: 0.0,
            at: D::DVector::default(),
            far: D::DVector::default(),
            reach: -1.0,
            normal: D::DVector::default(),
            carried: D::DVector::default(),
            fast_mass: 0.0,
            fast_speed: 0.0,
        }
    }
}

impl<D: Dim> PatchSum<D> {
    /// Adds a push of `w = m s` at `x` along `n`, `reach` out across the normal (see [`part`]),
    /// the surface having moved by `u` there.
    #[inline]
    pub(crate) fn add_push(
        &mut self,
        w: f64,
        x: D::Vector,
        reach: f32,
        n: D::Vector,
        u: D::Vector,
    ) {
        if reach > self.reach {
            self.reach = reach;
            self.far = D::widen(x);
        }
        self.push += w;
        self.at += D::widen(x) * w;
        self.normal += D::widen(n) * w;
        self.carried += D::widen(u) * w;
    }

    /// Adds a contact of mass `m` that came in at normal speed `speed`.
    #[inline]
    pub(crate) fn add_fast(&mut self, m: f64, speed: f64) {
        self.fast_mass += m;
        self.fast_speed += m * speed;
    }

    /// Adds another patch's sums.
    pub(crate) fn merge(&mut self, other: &Self) {
        if other.reach > self.reach {
            self.reach = other.reach;
            self.far = other.far;
        }
        self.push += other.push;
        self.at += other.at;
        self.normal += other.normal;
        self.carried += other.carried;
        self.fast_mass += other.fast_mass;
        self.fast_speed += other.fast_speed;
    }

    /// True when nothing was pushed.
    #[cfg(test)]
    pub(crate) fn is_empty(&self) -> bool {
        self.push <= 0.0 && self.fast_mass <= 0.0
    }
}
