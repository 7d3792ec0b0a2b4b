//! Every tunable number of the simulation, described once.
//!
//! [`PARAMS`] is the single table of parameters: unit, valid range, default and effect. The scene
//! loader validates against it, `softbody params` prints it, the app's sliders take their ranges and
//! tooltips from it, and the table below is generated from it (`softbody params --markdown`; a test
//! fails when the file and the table disagree).
//!
#![doc = include_str!("../../../docs/parameters.md")]

use std::fmt;

use crate::error::Error;

/// How a parameter's bound treats its end point.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The end point is allowed.
    Inclusive,
    /// The end point is not allowed.
    Exclusive,
}

/// One tunable parameter: what it is, its unit, its valid range and its default.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ParamSpec {
    /// The key in scene files and on the command line (`stiffness`).
    pub key: &'static str,
    /// A label for a UI ("Stiffness α").
    pub label: &'static str,
    /// The unit ("1" for a plain number).
    pub unit: &'static str,
    /// The smallest value, see [`ParamSpec::min_bound`].
    pub min: f64,
    /// Whether `min` itself is allowed.
    pub min_bound: Bound,
    /// The largest value, see [`ParamSpec::max_bound`].
    pub max: f64,
    /// Whether `max` itself is allowed.
    pub max_bound: Bound,
    /// The upper end of a UI slider (at most `max`; the full range stays valid in files).
    pub slider_max: f64,
    /// Whether a UI slider should be logarithmic.
    pub logarithmic: bool,
    /// The default value.
    pub default: f64,
    /// What changing it does.
    pub effect: &'static str,
    /// How it relates to the thesis program's variables, where it does.
    pub thesis: &'static str,
}

impl ParamSpec {
    /// True when `value` lies in the valid range (NaN never does).
    pub fn contains(&self, value: f64) -> bool {
        let above = match self.min_bound {
            Bound::Inclusive => value >= self.min,
            Bound::Exclusive => value > self.min,
        };
        let below = match self.max_bound {
            Bound::Inclusive => value <= self.max,
            Bound::Exclusive => value < self.max,
        };
        above && below
    }

    /// Checks `value` against the range and returns it as f32.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming this parameter when `value` is NaN, infinite or out of range.
    pub fn check(&self, value: f64) -> Result<f32, Error> {
        if value.is_finite() && self.contains(value) {
            Ok(value as f32)
        } else {
            Err(Error::InvalidParameter {
                name: self.key.to_string(),
                value,
                expected: self.range_text(),
            })
        }
    }

    /// The range in interval notation, e.g. `(0, 1]`.
    pub fn range_text(&self) -> String {
        let open = if self.min_bound == Bound::Inclusive {
            '['
        } else {
            '('
        };
        let close = if self.max_bound == Bound::Inclusive {
            ']'
        } else {
            ')'
        };
        format!("{open}{}, {}{close}", fmt_num(self.min), fmt_num(self.max))
    }

    /// The default as f32.
    pub fn default_f32(&self) -> f32 {
        self.default as f32
    }
}

impl fmt::Display for ParamSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ({}): {}, unit {}, default {}. {}",
            self.key,
            self.label,
            self.range_text(),
            self.unit,
            fmt_num(self.default),
            self.effect
        )
    }
}

fn fmt_num(v: f64) -> String {
    if v == f64::MAX {
        "∞".to_string()
    } else {
        format!("{v}")
    }
}

/// Stiffness α: the fraction of the way to its goal a particle's velocity is pulled towards per step.
pub const STIFFNESS: ParamSpec = ParamSpec {
    key: "stiffness",
    label: "Stiffness α",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: true,
    default: 0.1,
    effect: "How hard particles are pulled to their goals: a step adds α·(g − x)/h to the velocity. \
             Higher is stiffer and faster to return; 1 reaches the goal in one undamped step. In the \
             release mode (the thesis's settle) α is per step. In the continuous mode and the \
             physical world it is per reference step of 1/60 s, and a step or substep of h takes \
             α_h = α r²/(1 − α + α r²), r = h·60: a spring of k = 3600·α/(1 − α) per s², the \
             same at any dt and substep count.",
    thesis: "the thesis's stiffness factor `a`",
};

/// Damping: the fraction of the wobble's velocity removed per step.
pub const DAMPING: ParamSpec = ParamSpec {
    key: "damping",
    label: "Damping",
    unit: "1 per step",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1.0,
    max_bound: Bound::Exclusive,
    slider_max: 0.99,
    logarithmic: false,
    default: 0.1,
    effect: "Fraction of the wobble's velocity lost each step: in the continuous mode \
             v ← v_r + (1 − damping)·(v − v_r) per reference step of 1/60 s ((1 − damping)^(h·60) \
             kept per step or substep of h), v_r the body's rigid motion (its momentum and angular \
             momentum), so the body calms down but flies and spins on; in the release mode the \
             thesis's v ← (1 − damping)·(…) per step. 0 oscillates for ever; near 1 creeps back \
             without overshoot.",
    thesis: "1 − the thesis's damping factor `fp`",
};

/// Air drag: the rate at which a body's whole motion slows.
pub const AIR_DRAG: ParamSpec = ParamSpec {
    key: "air_drag",
    label: "Air drag",
    unit: "1/s",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 100.0,
    max_bound: Bound::Inclusive,
    slider_max: 10.0,
    logarithmic: false,
    default: 0.0,
    effect: "Slows every particle's velocity, flight and spin included, by v ← v·e^(−air_drag·h) \
             per (sub)step of h seconds: a body thrown with no other force slows to 1/e of its \
             speed in 1/air_drag seconds. 0 (the default) lets it fly on. Continuous mode only.",
    thesis: "",
};

/// The fixed step interval h.
pub const DT: ParamSpec = ParamSpec {
    key: "dt",
    label: "Step interval h",
    unit: "s",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 10.0,
    max_bound: Bound::Inclusive,
    slider_max: 0.5,
    logarithmic: true,
    default: 0.1,
    effect: "Simulated time per step. The app runs one step per h of wall time, whatever the frame \
             rate; smaller h gives smoother motion at more steps per second.",
    thesis: "the thesis's `interval` (100 ms), here in seconds",
};

/// β: blend between the rigid pose and the linear or quadratic fit.
pub const BETA: ParamSpec = ParamSpec {
    key: "beta",
    label: "Deformation β",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.5,
    effect: "Goals follow β·A + (1 − β)·R: 0 is rigid, 1 lets the body keep any linear (or \
             quadratic) deformation. Unused by the rigid mode.",
    thesis: "",
};

/// Particle spacing of blueprint bodies.
pub const SPACING: ParamSpec = ParamSpec {
    key: "spacing",
    label: "Particle spacing",
    unit: "world units",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0e6,
    max_bound: Bound::Inclusive,
    slider_max: 32.0,
    logarithmic: false,
    default: 6.0,
    effect: "Distance between neighbouring blueprint cells. The app's world unit is one pixel at \
             zoom 1.",
    thesis: "`pointSize + offset`",
};

/// Length L of the inverse-distance drag falloff.
pub const FALLOFF_LENGTH: ParamSpec = ParamSpec {
    key: "falloff_length",
    label: "Falloff length L",
    unit: "world units",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0e6,
    max_bound: Bound::Inclusive,
    slider_max: 100.0,
    logarithmic: true,
    default: 1.0,
    effect: "Inverse-distance drag: a particle at rest distance d from the grabbed one moves by \
             min(1, L/d) of the drag. Larger L drags more of the body along.",
    thesis: "the thesis divides by d in pixels: L = 1",
};

/// Radius r of the Gaussian drag falloff.
pub const GAUSSIAN_RADIUS: ParamSpec = ParamSpec {
    key: "radius",
    label: "Gaussian radius r",
    unit: "world units",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0e6,
    max_bound: Bound::Inclusive,
    slider_max: 200.0,
    logarithmic: true,
    default: 30.0,
    effect: "Gaussian drag: a particle at rest distance d moves by exp(−(d/r)²) of the drag. A \
             smooth bump, no kink at the grabbed particle.",
    thesis: "",
};

/// Pick radius for grabbing a particle.
pub const PICK_RADIUS: ParamSpec = ParamSpec {
    key: "pick_radius",
    label: "Pick radius",
    unit: "world units",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: f64::MAX,
    max_bound: Bound::Inclusive,
    slider_max: 100.0,
    logarithmic: true,
    default: 12.0,
    effect: "How far from a particle a press (or a drag's `at`) may be and still grab it; the \
             nearest particle within it is taken.",
    thesis: "the thesis's proximity search (`checkProximity`)",
};

/// Position tolerance of rest detection, relative to the spacing.
pub const REST_POSITION_TOLERANCE: ParamSpec = ParamSpec {
    key: "rest_position_tolerance",
    label: "Rest position tolerance",
    unit: "× spacing",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 0.1,
    logarithmic: true,
    default: 1.0e-3,
    effect: "A body is at rest when every particle is within this distance of its goal (and \
             slower than the velocity tolerance). Never tighter than 4 steps of the f32 grid \
             where the body is, more under weak damping (far from the origin f32 resolves no \
             less).",
    thesis: "the thesis's `eps` in its stop test",
};

/// Velocity tolerance of rest detection, relative to the spacing.
pub const REST_VELOCITY_TOLERANCE: ParamSpec = ParamSpec {
    key: "rest_velocity_tolerance",
    label: "Rest velocity tolerance",
    unit: "× spacing per s",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 1.0e3,
    max_bound: Bound::Inclusive,
    slider_max: 0.1,
    logarithmic: true,
    default: 1.0e-3,
    effect: "A body is at rest when every particle is slower than this (and within the position \
             tolerance of its goal). Never tighter than 4 steps of the f32 grid where the body is \
             per step, more under weak damping.",
    thesis: "the thesis's zero-velocity check",
};

/// Cap on steps per frame of the fixed-step clock.
pub const MAX_STEPS_PER_FRAME: ParamSpec = ParamSpec {
    key: "max_steps_per_frame",
    label: "Max steps per frame",
    unit: "steps",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 100_000.0,
    max_bound: Bound::Inclusive,
    slider_max: 100.0,
    logarithmic: true,
    default: 8.0,
    effect: "The clock runs at most this many steps for one frame and drops the rest of a long \
             frame's time, so one slow frame cannot snowball into slower ones.",
    thesis: "",
};

/// Gravity: the world's uniform acceleration, per component.
pub const GRAVITY: ParamSpec = ParamSpec {
    key: "gravity",
    label: "Gravity",
    unit: "world units/s²",
    min: -1.0e5,
    min_bound: Bound::Inclusive,
    max: 1.0e5,
    max_bound: Bound::Inclusive,
    slider_max: 1000.0,
    logarithmic: false,
    default: 0.0,
    effect: "Acceleration of every particle of every continuous-mode body, per component ([gx, gy] in \
             scenes; y is up, so falling is negative y). The app's slider sets how hard bodies fall. \
             Off in the thesis's scenes.",
    thesis: "",
};

/// Restitution of walls and obstacles.
pub const RESTITUTION: ParamSpec = ParamSpec {
    key: "restitution",
    label: "Restitution",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.2,
    effect: "How fast a body leaves a wall, obstacle or other body, relative to how fast it came \
             in: the body's rigid motion at the contact leaves at this times its incoming normal \
             speed, so a stiff block dropped on a floor bounces to about restitution² of its height. \
             0 stops it dead. Slow contacts (resting on a floor) never bounce.",
    thesis: "",
};

/// Friction of walls, obstacles and particle contacts.
pub const FRICTION: ParamSpec = ParamSpec {
    key: "friction",
    label: "Friction",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.3,
    effect: "Coulomb friction of every contact, for the body as a whole: the sliding where a body \
             touches a wall, obstacle or other body is stopped by an impulse of at most this times \
             the normal impulse of that whole contact. A body sticks on a slope below \
             tan θ = friction and slides above it, slowing by g·(sin θ − friction·cos θ). 0 is ice.",
    thesis: "",
};

/// Collision radius of a particle, relative to the spacing.
pub const COLLISION_RADIUS: ParamSpec = ParamSpec {
    key: "collision_radius",
    label: "Collision radius",
    unit: "× spacing",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 4.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.5,
    effect: "Particles collide as discs of this radius: with walls, obstacles and other bodies' \
             particles. 0.5 makes neighbours of a lattice just touch.",
    thesis: "",
};

/// Substeps of a world step.
pub const SUBSTEPS: ParamSpec = ParamSpec {
    key: "substeps",
    label: "Substeps",
    unit: "steps",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 64.0,
    max_bound: Bound::Inclusive,
    slider_max: 16.0,
    logarithmic: false,
    default: 1.0,
    effect: "Each step of a physical world is split into at least this many substeps of \
             dt/substeps. More make contacts finer and stacks firmer; bodies stay as stiff \
             (stiffness and damping are per second, not per substep). The world adds substeps of \
             its own wherever a particle or a kinematic obstacle would otherwise travel further than \
             a collision radius in one (up to 64; past that, speeds are capped and the cap reported).",
    thesis: "",
};

/// Collision projection passes per substep.
pub const COLLISION_ITERATIONS: ParamSpec = ParamSpec {
    key: "collision_iterations",
    label: "Collision iterations",
    unit: "passes",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 32.0,
    max_bound: Bound::Inclusive,
    slider_max: 8.0,
    logarithmic: false,
    default: 2.0,
    effect: "Passes over the particle contacts per substep. More passes push piled-up particles \
             apart more completely, at a cost per pass.",
    thesis: "",
};

/// Plastic yield: the elastic strain a body takes before it starts to flow.
pub const PLASTIC_YIELD: ParamSpec = ParamSpec {
    key: "plasticity.yield",
    label: "Plastic yield",
    unit: "1 (strain)",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 10.0,
    max_bound: Bound::Inclusive,
    slider_max: 1.0,
    logarithmic: false,
    default: 0.05,
    effect: "Müller et al. 2005's c_yield: while the body's strain ‖S − I‖ (S its stretch, free of \
             rotation) is below this it is elastic and comes back; above it the rest shape creeps.",
    thesis: "the thesis's elastic limit",
};

/// Plastic creep: how fast the rest shape follows a deformation past the yield.
pub const PLASTIC_CREEP: ParamSpec = ParamSpec {
    key: "plasticity.creep",
    label: "Plastic creep",
    unit: "1/s",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 1000.0,
    max_bound: Bound::Inclusive,
    slider_max: 20.0,
    logarithmic: false,
    default: 2.0,
    effect: "Müller et al. 2005's c_creep: past the yield the plastic state moves towards the current \
             stretch by h·creep of the way per step (at most all of it: h·creep is capped at 1, so a \
             large creep with a long step cannot overshoot). 0 is perfectly elastic.",
    thesis: "",
};

/// Plastic maximum: the largest plastic deformation.
pub const PLASTIC_MAX: ParamSpec = ParamSpec {
    key: "plasticity.max",
    label: "Plastic max",
    unit: "1 (strain)",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: 10.0,
    max_bound: Bound::Inclusive,
    slider_max: 2.0,
    logarithmic: false,
    default: 0.5,
    effect: "Müller et al. 2005's c_max: the plastic state's distance from the original shape \
             ‖Sp − I‖ is capped here, so a body can be squashed only so far for good.",
    thesis: "",
};

/// Half-width of a lattice region (FastLSM).
pub const REGION_WIDTH: ParamSpec = ParamSpec {
    key: "regions.width",
    label: "Region half-width w",
    unit: "lattice cells",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 5.0,
    max_bound: Bound::Inclusive,
    slider_max: 5.0,
    logarithmic: false,
    default: 1.0,
    effect: "Each particle's region spans w lattice cells each way ((2w+1)² cells in 2D); goals \
             average the regions' rigid fits. Small w: a floppy body that bends locally; large w: \
             stiffer, closer to one rigid piece. The cost per step does not grow with w.",
    thesis: "",
};

/// Fracture: the stretch at which a link breaks.
pub const FRACTURE_STRAIN: ParamSpec = ParamSpec {
    key: "fracture.strain",
    label: "Breaking strain",
    unit: "1",
    min: 0.0,
    min_bound: Bound::Exclusive,
    max: 10.0,
    max_bound: Bound::Inclusive,
    slider_max: 2.0,
    logarithmic: true,
    default: 0.5,
    effect: "A link between neighbouring particles breaks when it is stretched past this fraction \
             of its rest length (0.5: at 1.5 times it). Small: brittle, it tears at a tug; large: \
             tough. A body that no unbroken link holds together falls apart into pieces.",
    thesis: "",
};

/// Fracture: the bend at which a link breaks.
pub const FRACTURE_ROTATION: ParamSpec = ParamSpec {
    key: "fracture.rotation",
    label: "Breaking bend",
    unit: "rad",
    min: 0.0,
    min_bound: Bound::Inclusive,
    max: std::f64::consts::PI,
    max_bound: Bound::Inclusive,
    slider_max: std::f64::consts::PI,
    logarithmic: false,
    default: 0.0,
    effect: "With lattice regions, a link also breaks when the rotations of the regions at its \
             two ends differ by more than this angle (FastLSM's test): a body snaps where it is \
             bent sharply. 0: off. Without regions a body has one rotation and this never acts.",
    thesis: "",
};

/// Fracture: how many links may break in one step.
pub const FRACTURE_MAX_BREAKS: ParamSpec = ParamSpec {
    key: "fracture.max_breaks_per_step",
    label: "Breaks per step",
    unit: "links",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 1e6,
    max_bound: Bound::Inclusive,
    slider_max: 1000.0,
    logarithmic: true,
    default: 32.0,
    effect: "At most this many links break in one step, the most strained first (ties by link \
             order): a crack runs through a body over several steps instead of shattering it at \
             once. Cuts are not limited.",
    thesis: "",
};

/// Fracture: the smallest piece that keeps a shape.
pub const FRACTURE_MIN_PIECE: ParamSpec = ParamSpec {
    key: "fracture.min_piece",
    label: "Smallest piece",
    unit: "particles",
    min: 1.0,
    min_bound: Bound::Inclusive,
    max: 1e6,
    max_bound: Bound::Inclusive,
    slider_max: 100.0,
    logarithmic: true,
    default: 3.0,
    effect: "A piece broken off with fewer particles than this keeps no shape: each of its \
             particles becomes debris, a body of one particle that falls and collides. No particle \
             is ever dropped.",
    thesis: "",
};

/// Every parameter, in the order a UI lists them.
pub const PARAMS: &[&ParamSpec] = &[
    &STIFFNESS,
    &DAMPING,
    &AIR_DRAG,
    &DT,
    &BETA,
    &SPACING,
    &FALLOFF_LENGTH,
    &GAUSSIAN_RADIUS,
    &PICK_RADIUS,
    &REST_POSITION_TOLERANCE,
    &REST_VELOCITY_TOLERANCE,
    &MAX_STEPS_PER_FRAME,
    &GRAVITY,
    &RESTITUTION,
    &FRICTION,
    &COLLISION_RADIUS,
    &SUBSTEPS,
    &COLLISION_ITERATIONS,
    &PLASTIC_YIELD,
    &PLASTIC_CREEP,
    &PLASTIC_MAX,
    &REGION_WIDTH,
    &FRACTURE_STRAIN,
    &FRACTURE_ROTATION,
    &FRACTURE_MAX_BREAKS,
    &FRACTURE_MIN_PIECE,
];

/// Looks a parameter up by its key.
pub fn find(key: &str) -> Option<&'static ParamSpec> {
    PARAMS.iter().copied().find(|p| p.key == key)
}

/// The parameter table as Markdown (the content of `docs/parameters.md`).
pub fn markdown_table() -> String {
    let mut s = String::from(
        "| key | parameter | unit | range | default | effect | thesis |\n|---|---|---|---|---|---|---|\n",
    );
    for p in PARAMS {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} |\n",
            p.key,
            p.label,
            p.unit,
            p.range_text(),
            fmt_num(p.default),
            p.effect,
            if p.thesis.is_empty() { "–" } else { p.thesis }
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_lie_in_their_ranges_and_keys_are_unique() {
        for p in PARAMS {
            assert!(
                p.contains(p.default),
                "{} default {} outside {}",
                p.key,
                p.default,
                p.range_text()
            );
            assert!(p.slider_max <= p.max, "{}", p.key);
            assert_eq!(
                PARAMS.iter().filter(|q| q.key == p.key).count(),
                1,
                "{}",
                p.key
            );
        }
    }

    #[test]
    fn check_rejects_nan_infinity_and_out_of_range() {
        assert!(STIFFNESS.check(f64::NAN).is_err());
        assert!(STIFFNESS.check(f64::INFINITY).is_err());
        assert!(STIFFNESS.check(0.0).is_err());
        assert!(STIFFNESS.check(1.0).is_ok());
        assert!(DAMPING.check(1.0).is_err());
        assert!(DAMPING.check(0.0).is_ok());
        let msg = STIFFNESS.check(1.5).unwrap_err().to_string();
        assert!(msg.contains("stiffness") && msg.contains("(0, 1]"), "{msg}");
    }

    #[test]
    fn docs_parameters_md_is_generated_from_the_table() {
        let file = include_str!("../../../docs/parameters.md");
        assert!(
            file.contains(&markdown_table()),
            "docs/parameters.md is stale: regenerate it with `softbody params --markdown`"
        );
    }
}
